//! The aircraft record as a C struct. Generated from the core's column table
//! (`psmodel::aircraft::NUMERIC_COLUMNS`) by `capi/src/tests/aircraft_mirror.rs`;
//! do not edit: regenerate with `cargo test -p psmodel-capi regenerate -- --ignored`.

use psmodel::aircraft::Aircraft;
use psmodel::limits::max_operating_eas_m_s;

/// Every value of one aircraft's row of Tables 1 and 2 (units as in data/aircraft.csv; the
/// integer columns first) and the quantities derived from it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PsmAircraftInfo {
    /// Year of first flight of the type.
    pub first_flight_year: u32,
    /// 1 if e_LS of Eq. (35) is multiplied by 1.075 (winglets; see the CSV header).
    pub winglets: u32,
    /// Nominal engine overall pressure ratio (OPR).
    pub nominal_opr: f64,
    /// Nominal engine bypass ratio (BPR), used by Eq. (29).
    pub nominal_bpr: f64,
    /// Maximum take-off static thrust (F00)_ISA, all engines, kN.
    pub max_takeoff_thrust_kn: f64,
    /// Fuel flow at maximum take-off thrust, all engines, kg/s (Section 8).
    pub max_takeoff_fuel_flow_kg_s: f64,
    /// Fuel flow at flight idle, sea-level static, all engines, kg/s (Eq. 65).
    pub flight_idle_fuel_flow_kg_s: f64,
    /// Engine characteristic Mach number M_EC (Eq. E4).
    pub m_ec: f64,
    /// Engine characteristic throttle ratio TR_EC (Eq. E4).
    pub tr_ec: f64,
    /// Overall efficiency at the design optimum (η_o)_DO.
    pub eta_o_do: f64,
    /// η₁ of the engine paper (Ref. 6); kept for completeness, unused here.
    pub eta_1: f64,
    /// Total thrust coefficient at the design optimum (C_T)_DO (= drag coefficient).
    pub c_t_do: f64,
    /// Turbine entry temperature at maximum continuous climb (TET)_MCC, K.
    pub tet_mcc_k: f64,
    /// Reference wing area S_ref (Airbus definition), m².
    pub wing_area_m2: f64,
    /// Wing span s, m.
    pub wing_span_m: f64,
    /// Maximum fuselage width b_f, m.
    pub fuselage_width_m: f64,
    /// Wing quarter-chord sweep Λ_w, degrees.
    pub sweep_deg: f64,
    /// Zero-lift drag factor ψ₀ of Eq. (32).
    pub psi_0: f64,
    /// Weight parameter ψ₆ of Eq. (49) (gives MTOM).
    pub psi_6: f64,
    /// Design optimum Mach number M_DO.
    pub m_do: f64,
    /// Reynolds number at the design optimum (R^ac)_DO (check value, Eq. 34).
    pub reynolds_do: f64,
    /// Lift coefficient at the design optimum (C_L)_DO.
    pub c_l_do: f64,
    /// Technology-level Mach number (M_TF)^ac of Eq. (41).
    pub m_tf: f64,
    /// Wave-drag coefficient j₁ of Eq. (42).
    pub j_1: f64,
    /// Wave-drag onset j₂ of Eq. (42).
    pub j_2: f64,
    /// Maximum certified flight level (FL)_MO (cabin-pressure limit, Eq. 58).
    pub fl_mo: f64,
    /// Maximum operating Mach number M_MO.
    pub m_mo: f64,
    /// Maximum take-off mass from ψ₆, Eq. (49), kg.
    pub mtom_kg: f64,
    /// Aspect ratio s²/S_ref, Eq. (31), dimensionless.
    pub aspect_ratio: f64,
    /// Characteristic length S_ref^½ of Eq. (34), m.
    pub reference_length_m: f64,
    /// Maximum operating equivalent airspeed (V_EAS)_MO, Eq. (63), m/s.
    pub max_operating_eas_m_s: f64,
}

impl PsmAircraftInfo {
    /// The values of `aircraft`.
    pub fn of(aircraft: &Aircraft) -> PsmAircraftInfo {
        let r = &aircraft.record;
        PsmAircraftInfo {
            first_flight_year: u32::from(r.first_flight_year),
            winglets: u32::from(r.winglets),
            nominal_opr: r.nominal_opr,
            nominal_bpr: r.nominal_bpr,
            max_takeoff_thrust_kn: r.max_takeoff_thrust_kn,
            max_takeoff_fuel_flow_kg_s: r.max_takeoff_fuel_flow_kg_s,
            flight_idle_fuel_flow_kg_s: r.flight_idle_fuel_flow_kg_s,
            m_ec: r.m_ec,
            tr_ec: r.tr_ec,
            eta_o_do: r.eta_o_do,
            eta_1: r.eta_1,
            c_t_do: r.c_t_do,
            tet_mcc_k: r.tet_mcc_k,
            wing_area_m2: r.wing_area_m2,
            wing_span_m: r.wing_span_m,
            fuselage_width_m: r.fuselage_width_m,
            sweep_deg: r.sweep_deg,
            psi_0: r.psi_0,
            psi_6: r.psi_6,
            m_do: r.m_do,
            reynolds_do: r.reynolds_do,
            c_l_do: r.c_l_do,
            m_tf: r.m_tf,
            j_1: r.j_1,
            j_2: r.j_2,
            fl_mo: r.fl_mo,
            m_mo: r.m_mo,
            mtom_kg: aircraft.mtom_kg,
            aspect_ratio: aircraft.aspect_ratio,
            reference_length_m: aircraft.reference_length_m,
            max_operating_eas_m_s: max_operating_eas_m_s(aircraft),
        }
    }
}
