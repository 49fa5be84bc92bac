//! Emissions that follow from the fuel burnt alone: carbon dioxide, water vapour and
//! sulphur dioxide, each a fixed mass per kilogram of fuel (an emission index). NOx, CO,
//! unburnt hydrocarbons and soot depend on the engine and its thrust setting, not on
//! the fuel alone, and are not estimated here.

use crate::error::ModelError;
use serde::Serialize;

/// Emission indices, kg of the species per kg of fuel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EmissionIndices {
    /// CO₂: 3.16 kg/kg for Jet A / Jet A-1 (ICAO CORSIA's conversion factor; complete
    /// combustion of a fuel with 86 % carbon by mass gives 3.15–3.16).
    pub co2_kg_per_kg: f64,
    /// H₂O: 1.23 kg/kg (a fuel with 13.8 % hydrogen by mass: 0.138 × 18.015/2.016).
    pub h2o_kg_per_kg: f64,
    /// SO₂: 1.2 g/kg, from a fuel sulphur content of 600 ppm by mass, all of it
    /// oxidised to SO₂ (32.06 g of S give 64.06 g of SO₂).
    pub so2_kg_per_kg: f64,
}

impl Default for EmissionIndices {
    fn default() -> Self {
        EmissionIndices {
            co2_kg_per_kg: 3.16,
            h2o_kg_per_kg: 1.23,
            so2_kg_per_kg: 600e-6 * 64.06 / 32.06,
        }
    }
}

/// Emitted masses, kg.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Emissions {
    pub co2_kg: f64,
    pub h2o_kg: f64,
    pub so2_kg: f64,
}

impl EmissionIndices {
    /// Checks the indices (each 0 to 10 kg/kg; the error names the field).
    pub fn validate(&self) -> Result<(), ModelError> {
        for (field, v) in [
            ("co2_kg_per_kg", self.co2_kg_per_kg),
            ("h2o_kg_per_kg", self.h2o_kg_per_kg),
            ("so2_kg_per_kg", self.so2_kg_per_kg),
        ] {
            if !(v.is_finite() && (0.0..=10.0).contains(&v)) {
                return Err(ModelError::InvalidInput {
                    field,
                    value: v,
                    allowed: "0 to 10 kg per kg of fuel",
                });
            }
        }
        Ok(())
    }

    /// The emissions of `fuel_kg` of fuel.
    pub fn of(&self, fuel_kg: f64) -> Emissions {
        Emissions {
            co2_kg: self.co2_kg_per_kg * fuel_kg,
            h2o_kg: self.h2o_kg_per_kg * fuel_kg,
            so2_kg: self.so2_kg_per_kg * fuel_kg,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn emissions_are_fuel_times_index() {
        let ei = EmissionIndices::default();
        let e = ei.of(1000.0);
        assert_eq!(e.co2_kg, 3160.0);
        assert_eq!(e.h2o_kg, 1230.0);
        // 600 ppm of sulphur: 1.199 g of SO2 per kg of fuel.
        assert!((e.so2_kg - 1.1989).abs() < 1e-3, "{}", e.so2_kg);
        // H2O from 13.8 % hydrogen by mass.
        assert!((0.138 * 18.015 / 2.016 - ei.h2o_kg_per_kg).abs() < 0.01);
        assert!(EmissionIndices {
            co2_kg_per_kg: f64::NAN,
            ..ei
        }
        .validate()
        .is_err());
        ei.validate().unwrap();
    }
}
