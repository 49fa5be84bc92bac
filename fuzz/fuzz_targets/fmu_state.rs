//! FMU state deserialisation (`fmi2DeSerializeFMUstate`'s parser) on bytes that are a
//! real serialized state with arbitrary patches, truncations or appendices, so that the
//! fuzzer gets past the magic and the build's GUID; patched and cut states are sealed
//! again with the format's checksum (FNV-1a 64 of the bytes before it), so that the
//! field checks behind it are reached too. A state that is accepted serializes
//! to bytes that are accepted again and give the same bytes (a fixed point).
#![no_main]

use libfuzzer_sys::fuzz_target;
use psmodel_fmu::model::ModelData;
use psmodel_fmu::snapshot::{deserialize, serialize};

/// FNV-1a, 64 bit (the format's checksum).
fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Replaces the last 8 bytes by the checksum of the bytes before them.
fn seal(bytes: &mut Vec<u8>) {
    if bytes.len() >= 8 {
        let body = bytes.len() - 8;
        let sum = fnv1a_64(&bytes[..body]).to_le_bytes();
        bytes[body..].copy_from_slice(&sum);
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let mut bytes = serialize(&ModelData::initial());
    match mode % 4 {
        // Raw bytes.
        0 => bytes = rest.to_vec(),
        // Patches: (offset, value) pairs.
        1 | 2 => {
            for pair in rest.chunks_exact(3) {
                let at = u16::from_le_bytes([pair[0], pair[1]]) as usize;
                let len = bytes.len();
                bytes[at % len] = pair[2];
            }
            if mode % 4 == 2 {
                bytes.truncate(rest.len() * 7 % (bytes.len() + 1));
            }
            seal(&mut bytes);
        }
        // Appended bytes.
        _ => bytes.extend_from_slice(rest),
    }
    if let Ok(state) = deserialize(&bytes) {
        let canonical = serialize(&state);
        let again = deserialize(&canonical).expect("a serialized accepted state is accepted");
        assert_eq!(serialize(&again), canonical);
    }
});
