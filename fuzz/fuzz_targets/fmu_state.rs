//! FMU state deserialisation (`fmi2DeSerializeFMUstate`'s parser) on bytes that are a
//! real serialized state with arbitrary patches, truncations or appendices, so that the
//! fuzzer gets past the magic and the build's GUID. A state that is accepted serializes
//! to bytes that are accepted again and give the same bytes (a fixed point).
#![no_main]

use libfuzzer_sys::fuzz_target;
use psmodel_fmu::instance::{deserialize, serialize, ModelData};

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
