//! FMU state snapshots (fmi2GetFMUstate …) and their byte form (fmi2SerializeFMUstate,
//! fmi2DeSerializeFMUstate).
//!
//! A serialised state is checked field by field when read back, and carries a checksum:
//! a state of another build (other GUID), a truncated or altered one, or one with any
//! value the FMU could not have produced (NaN, a value outside its variable's range, a
//! mass that does not add up, an unknown item) is refused with the reason.

use crate::mode::Mode;
use crate::model::{envelope_status_bits, model_status_bits, ModelData, MODEL_STATUS_OTHER_ERROR};
use crate::variables::*;
use psmodel::error::MessageValue;
use psmodel::AircraftDatabase;

const STATE_MAGIC: u64 = 0x5053_4d5f_5354_4154; // "PSM_STAT"

/// A boxed FMU state as handed to the master (`fmi2FMUstate`).
#[derive(Debug, Clone)]
pub struct SavedState {
    magic: u64,
    pub data: ModelData,
}

impl SavedState {
    pub fn new(data: ModelData) -> SavedState {
        SavedState {
            magic: STATE_MAGIC,
            data,
        }
    }
    pub fn is_valid(&self) -> bool {
        self.magic == STATE_MAGIC
    }
    pub fn invalidate(&mut self) {
        self.magic = 0;
    }
}

const SERIAL_MAGIC: &[u8; 8] = b"PSFMUST2";

/// FNV-1a, 64 bit: the checksum at the end of a serialised state.
fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The byte form of a state: magic, GUID, mode, times, flags, the `aircraft_type` code,
/// all values (little-endian), then the FNV-1a 64 checksum of everything before it.
pub fn serialize(data: &ModelData) -> Vec<u8> {
    // The outputs of the last step are serialised as written values.
    let written;
    let data = if data.outputs_pending {
        let mut d = data.clone();
        d.write_end_of_step();
        written = d;
        &written
    } else {
        data
    };
    let guid = crate::model_description::guid().as_bytes();
    let code = data.aircraft_by_code.map_or("", |a| a.icao()).as_bytes();
    let mut b = Vec::with_capacity(serialized_size(data));
    b.extend_from_slice(SERIAL_MAGIC);
    b.push(guid.len() as u8);
    b.extend_from_slice(guid);
    b.push(data.mode as u8);
    b.extend_from_slice(&data.start_time.to_le_bytes());
    b.push(data.stop_time.is_some() as u8);
    b.extend_from_slice(&data.stop_time.unwrap_or(0.0).to_le_bytes());
    b.extend_from_slice(&data.time.to_le_bytes());
    b.extend_from_slice(&data.last_successful_time.to_le_bytes());
    b.push(data.terminated as u8);
    b.push(data.outputs_current as u8);
    b.push(code.len() as u8);
    b.extend_from_slice(code);
    for x in data.real {
        b.extend_from_slice(&x.to_le_bytes());
    }
    for x in data.integer {
        b.extend_from_slice(&x.to_le_bytes());
    }
    for x in data.boolean {
        b.push(x as u8);
    }
    for x in data.input_derivatives {
        b.extend_from_slice(&x.to_le_bytes());
    }
    let checksum = fnv1a_64(&b);
    b.extend_from_slice(&checksum.to_le_bytes());
    b
}

/// Size of `serialize(data)` in bytes.
pub fn serialized_size(data: &ModelData) -> usize {
    // magic, GUID length + GUID, mode, start time, stop flag + stop time, time, last
    // successful time, two flags, code length + code, the value arrays, checksum.
    8 + 1
        + crate::model_description::guid().len()
        + 1
        + 8
        + 1
        + 8
        + 8
        + 8
        + 2
        + 1
        + data.aircraft_by_code.map_or(0, |a| a.icao().len())
        + N_VARIABLES * (8 + 4 + 1 + 8)
        + 8
}

struct ByteReader<'a> {
    bytes: &'a [u8],
}

impl<'a> ByteReader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.bytes.len() < n {
            return Err("the byte vector is too short".into());
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Ok(head)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn bool(&mut self, what: &str) -> Result<bool, String> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            x => Err(format!("{what}: invalid boolean byte {x}")),
        }
    }
    fn f64(&mut self) -> Result<f64, String> {
        let mut a = [0; 8];
        a.copy_from_slice(self.take(8)?);
        Ok(f64::from_le_bytes(a))
    }
    /// A time: finite.
    fn time(&mut self, what: &str) -> Result<f64, String> {
        let x = self.f64()?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(format!("{what} = {} is not finite", MessageValue(x)))
        }
    }
    fn i32(&mut self) -> Result<i32, String> {
        let mut a = [0; 4];
        a.copy_from_slice(self.take(4)?);
        Ok(i32::from_le_bytes(a))
    }
}

/// Parses `serialize`'s output; every field is checked (see [`validate`]).
pub fn deserialize(bytes: &[u8]) -> Result<ModelData, String> {
    if bytes.len() < SERIAL_MAGIC.len() || &bytes[..SERIAL_MAGIC.len()] != SERIAL_MAGIC {
        return Err("not a serialized PollSchumann FMU state".into());
    }
    if bytes.len() < SERIAL_MAGIC.len() + 8 {
        return Err("the byte vector is too short".into());
    }
    let (body, sum) = bytes.split_at(bytes.len() - 8);
    let mut r = ByteReader { bytes: body };
    r.take(SERIAL_MAGIC.len())?;
    let n = r.u8()? as usize;
    let guid = r.take(n)?;
    if guid != crate::model_description::guid().as_bytes() {
        return Err("the state was serialized by another build of the FMU (GUID differs)".into());
    }
    let mut expected = [0; 8];
    expected.copy_from_slice(sum);
    if u64::from_le_bytes(expected) != fnv1a_64(body) {
        return Err("the checksum does not match: the bytes were altered or cut".into());
    }
    let code = r.u8()?;
    let mode = Mode::from_code(code).ok_or_else(|| format!("invalid mode code {code}"))?;
    let start_time = r.time("startTime")?;
    let has_stop = r.bool("stop time flag")?;
    let stop = r.time("stopTime")?;
    let time = r.time("time")?;
    let last_successful_time = r.time("last successful time")?;
    let terminated = r.bool("terminated")?;
    let outputs_current = r.bool("outputs current")?;
    let n = r.u8()? as usize;
    let icao = std::str::from_utf8(r.take(n)?).map_err(|_| "aircraft_type is not UTF-8")?;
    let aircraft_by_code = if icao.is_empty() {
        None
    } else {
        Some(
            AircraftDatabase::embedded()
                .get(icao)
                .map_err(|e| format!("aircraft_type: {e}"))?,
        )
    };
    let mut data = ModelData::initial();
    data.mode = mode;
    data.start_time = start_time;
    data.stop_time = has_stop.then_some(stop);
    data.time = time;
    data.last_successful_time = last_successful_time;
    data.terminated = terminated;
    data.outputs_current = outputs_current;
    data.aircraft_by_code = aircraft_by_code;
    for x in data.real.iter_mut() {
        *x = r.f64()?;
    }
    for x in data.integer.iter_mut() {
        *x = r.i32()?;
    }
    for (i, x) in data.boolean.iter_mut().enumerate() {
        *x = r.bool(VARIABLES[i].name)?;
    }
    for x in data.input_derivatives.iter_mut() {
        *x = r.f64()?;
    }
    if !r.bytes.is_empty() {
        return Err(format!("{} unexpected trailing bytes", r.bytes.len()));
    }
    validate(&data)?;
    let current = data.outputs_current;
    data.select_aircraft();
    data.outputs_current = current;
    Ok(data)
}

/// Checks that a state is one the FMU could have produced: every field is refused
/// with its name and value when not.
pub fn validate(d: &ModelData) -> Result<(), String> {
    let bad = |what: &str, x: f64, why: &str| Err(format!("{what} = {} {why}", MessageValue(x)));
    if d.mode == Mode::Fatal {
        return Err("the state is in the Fatal mode, from which nothing may continue".into());
    }
    if let Some(stop) = d.stop_time {
        if stop < d.start_time {
            return bad("stopTime", stop, "is before startTime");
        }
    }
    if d.time < d.start_time || d.last_successful_time < d.start_time {
        return bad(
            "time",
            d.time.min(d.last_successful_time),
            "is before startTime",
        );
    }
    if d.last_successful_time > d.time {
        return bad(
            "last successful time",
            d.last_successful_time,
            "is after the time",
        );
    }
    let initialised = d
        .mode
        .is_in(Mode::StepComplete as u8 | Mode::StepFailed as u8 | Mode::Terminated as u8);
    for v in &VARIABLES {
        let i = v.value_reference as usize;
        let (x, n, b, dx) = (
            d.real[i],
            d.integer[i],
            d.boolean[i],
            d.input_derivatives[i],
        );
        let name = v.name;
        if v.var_type != VarType::Real && x != 0.0 {
            return bad(name, x, "is stored as a Real, but the variable is not one");
        }
        if !matches!(v.var_type, VarType::Integer | VarType::Enumeration(_)) && n != 0 {
            return bad(
                name,
                n as f64,
                "is stored as an Integer, but the variable is not one",
            );
        }
        if v.var_type != VarType::Boolean && b {
            return Err(format!(
                "{name} is stored as a Boolean, but the variable is not one"
            ));
        }
        if !(dx.is_finite() && (dx == 0.0 || v.causality == Causality::Input)) {
            return bad(name, dx, "is not a possible input derivative");
        }
        match (v.var_type, v.causality) {
            (VarType::Real, Causality::Input | Causality::Parameter) if !v.accepts(x) => {
                return bad(name, x, "is outside the variable's range");
            }
            (VarType::Real, _) if !x.is_finite() => return bad(name, x, "is not finite"),
            (VarType::Enumeration(t), _) if !t.contains(n) => {
                return bad(name, n as f64, "is not the value of an item");
            }
            _ => {}
        }
    }
    let mass = d.real[VR_MASS as usize];
    let burned = d.real[VR_FUEL_BURNED as usize];
    let initial = d.real[VR_INITIAL_MASS as usize];
    if !(mass > 0.0 && mass <= VARIABLES[VR_INITIAL_MASS as usize].max.unwrap_or(f64::MAX)) {
        return bad("mass", mass, "is not a possible mass");
    }
    // Mass conservation (mass + fuel burned = initial mass) holds to rounding once the
    // integration has started; before, the mass follows initial_mass on the next Get.
    if initialised && (mass + burned - initial).abs() > 1e-9 * initial {
        return bad("mass", mass, "plus fuel_burned does not equal initial_mass");
    }
    let envelope = d.integer[VR_ENVELOPE_STATUS as usize];
    if envelope & !envelope_status_bits() != 0 {
        return bad("envelope_status", envelope as f64, "has an unknown bit");
    }
    let status = d.integer[VR_MODEL_STATUS as usize];
    if status < MODEL_STATUS_OTHER_ERROR || (status > 0 && status & !model_status_bits() != 0) {
        return bad("model_status", status as f64, "is not a model status");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::tests::initialised;

    /// Offset of `real[vr]` in a serialised state with an empty aircraft_type.
    fn real_at(data: &ModelData, vr: u32) -> usize {
        serialized_size(data) - 8 - N_VARIABLES * (8 + 4 + 1 + 8) + 8 * vr as usize
    }

    /// `bytes` with `real[vr] = x` and the checksum made right again (an attacker's or a
    /// buggy tool's state, not a bit flip).
    fn with_real(bytes: &[u8], data: &ModelData, vr: u32, x: f64) -> Vec<u8> {
        let mut b = bytes.to_vec();
        let at = real_at(data, vr);
        b[at..at + 8].copy_from_slice(&x.to_le_bytes());
        let n = b.len() - 8;
        let sum = fnv1a_64(&b[..n]);
        b[n..].copy_from_slice(&sum.to_le_bytes());
        b
    }

    #[test]
    fn serialization_round_trips_and_rejects_garbage() {
        let mut i = initialised();
        i.do_step(0.0, 100.0);
        let data = i.data.clone();
        let bytes = serialize(&data);
        assert_eq!(bytes.len(), serialized_size(&data));
        // The step's outputs, not yet written, come back written.
        assert!(data.outputs_pending);
        let mut written = data.clone();
        written.write_end_of_step();
        written.last_end = None;
        assert_eq!(deserialize(&bytes).unwrap(), written);
        assert_eq!(serialize(&written), bytes);
        assert!(deserialize(&bytes[..bytes.len() - 1]).is_err());
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(deserialize(&longer).is_err());
        let mut bad = bytes.clone();
        bad[0] = b'X';
        assert!(deserialize(&bad).is_err());
        assert!(deserialize(&[]).is_err());
        // One flipped bit anywhere after the GUID: the checksum refuses it.
        for at in [60, bytes.len() / 2, bytes.len() - 9] {
            let mut flipped = bytes.clone();
            flipped[at] ^= 4;
            let e = deserialize(&flipped).unwrap_err();
            assert!(e.contains("checksum"), "{at}: {e}");
        }
        let mut fatal = data.clone();
        fatal.mode = Mode::Fatal;
        assert!(deserialize(&serialize(&fatal))
            .unwrap_err()
            .contains("Fatal"));
    }

    /// A state with a right checksum but an impossible value is refused, naming it:
    /// NaN in an output or in the integrated mass (accepted before), values SetReal
    /// would refuse, a mass that does not add up.
    #[test]
    fn corrupted_values_are_refused_even_with_a_right_checksum() {
        let mut i = initialised();
        i.do_step(0.0, 100.0);
        i.data.write_end_of_step();
        let data = i.data.clone();
        let bytes = serialize(&data);
        let mass = data.real[VR_MASS as usize];
        for (vr, x) in [
            (VR_THRUST, f64::NAN),
            (VR_FUEL_FLOW, f64::INFINITY),
            (VR_MASS, f64::NAN),
            (VR_MASS, -1.0),
            (VR_MASS, mass + 1.0),
            (VR_FUEL_BURNED, f64::NAN),
            (VR_MACH, f64::NAN),
            (VR_MACH, 1.5),
            (VR_INITIAL_MASS, -1.0),
            (VR_AIR_TEMPERATURE, 100.0),
        ] {
            let e = deserialize(&with_real(&bytes, &data, vr, x)).unwrap_err();
            let name = VARIABLES[vr as usize].name;
            assert!(e.contains(name), "{}: {e}", VARIABLES[vr as usize].name);
        }
        // Integers and enumerations: an unknown aircraft item, an unknown status bit.
        for (vr, n, what) in [
            (VR_AIRCRAFT, 0, "aircraft"),
            (VR_AIRCRAFT, 68, "aircraft"),
            (VR_TEMPERATURE_INPUT, 3, "temperature_input"),
            (VR_ENVELOPE_STATUS, 1 << 20, "envelope_status"),
            (VR_MODEL_STATUS, -4, "model_status"),
            (VR_THRUST, 1, "thrust"),
        ] {
            let mut d = data.clone();
            d.integer[vr as usize] = n;
            let e = deserialize(&serialize(&d)).unwrap_err();
            assert!(e.contains(what), "{what}: {e}");
        }
        let mut d = data.clone();
        d.input_derivatives[VR_THRUST as usize] = 1.0;
        assert!(deserialize(&serialize(&d)).unwrap_err().contains("thrust"));
        let mut d = data.clone();
        d.last_successful_time = d.time + 1.0;
        assert!(deserialize(&serialize(&d)).is_err());
        // The unaltered state still passes.
        assert_eq!(
            deserialize(&with_real(&bytes, &data, VR_MACH, 0.7))
                .unwrap()
                .real[VR_MACH as usize],
            0.7
        );
    }

    #[test]
    fn the_aircraft_choice_round_trips() {
        let mut i = initialised();
        let db = AircraftDatabase::embedded();
        i.data.integer[VR_AIRCRAFT as usize] = db.position("B77W").unwrap() as i32 + 1;
        i.data.select_aircraft();
        let d = deserialize(&serialize(&i.data)).unwrap();
        assert_eq!((d.aircraft.icao(), d.aircraft_by_code), ("B77W", None));
        i.data.aircraft_by_code = Some(db.get("E190").unwrap());
        i.data.select_aircraft();
        let d = deserialize(&serialize(&i.data)).unwrap();
        assert_eq!(d.aircraft.icao(), "E190");
        assert_eq!(d, i.data);
    }
}
