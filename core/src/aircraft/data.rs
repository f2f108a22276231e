//! A generic agile fighter of the MiG-29 / F-16 class, with where each number comes from.
//!
//! "Public" figures are from open references (manufacturer brochures as reproduced in Jane's
//! All the World's Aircraft and in the Wikipedia articles on the MiG-29 and RD-33, and for
//! the inertia scaling the F-16 model of Stevens & Lewis, "Aircraft Control and Simulation",
//! 2nd ed., Table 3.5-1). "Estimate" marks numbers chosen by us (engineering judgement or a
//! textbook formula named beside them): this is a generic aircraft, not a validated model of
//! any type. The seed's store-release (I-22) and accident (Su-22M4) cases are flown with this
//! aircraft too; their data are not public.
//!
//! The seed's conditions for the Cobra (after Samoylovich) are met by construction and checked
//! by tests: statically unstable at moderate alpha (the leading-edge root extensions and the
//! forebody lift ahead of the cg while the swept wing's lift rolls off), a trim point above the
//! critical alpha with full nose-up stabilator, and a nose-down pitching moment with full
//! nose-down stabilator between 30 and 60 deg, growing beyond 60 deg (flat-plate centre of
//! pressure of the wing and tail aft of the cg).

use super::curve::Curve;
use super::engine::EngineParams;
use super::fuselage::{BodyStation, Fuselage, MAX_STATIONS};
use super::mass::{BasicMass, Store, MAX_STORES};
use super::strip::{ControlGains, SectionParams, Strip};
use super::vector::from_f64;
use super::vectoring::ThrustVectoring;
use super::{AircraftData, ControlLimits, MAX_STRIPS};
use crate::real::Real;

const DEG: f64 = core::f64::consts::PI / 180.0;

/// Wing span (m), public (MiG-29: 11.36 m).
pub const WING_SPAN_M: f64 = 11.36;
/// Wing area (m^2), public (MiG-29: 38 m^2).
pub const WING_AREA_M2: f64 = 38.0;
/// Root and tip chord of the trapezoidal reference wing (m): estimate, from S and b with a
/// taper ratio of 0.25 (MiG-29 planform drawings give about 0.25).
pub const ROOT_CHORD_M: f64 = 5.35;
/// See [`ROOT_CHORD_M`].
pub const TIP_CHORD_M: f64 = 1.34;
/// Mean aerodynamic chord (m) of that trapezoid: (2/3) c_r (1 + l + l^2) / (1 + l).
pub const MAC_M: f64 = 3.745;
/// Leading-edge sweep 42 deg (public), quarter-chord sweep 35.9 deg from the planform formula
/// tan L_n = tan L_LE - 4 n (1 - l) / (A (1 + l)).
pub const WING_SWEEP_C4_RAD: f64 = 35.9 * DEG;
/// Mass without stores (kg): estimate, between the public empty (about 11 000 kg) and normal
/// take-off mass (about 15 000 kg): half internal fuel, two short-range missiles.
pub const MASS_KG: f64 = 13_500.0;
/// Nozzle deflection limit of the MiG-29OVT's all-aspect KliVT nozzles on the RD-33: +-15 deg
/// in any plane (public: the figure Klimov gives for the nozzle, as reproduced in the
/// Wikipedia article on the RD-33; not checked against a primary source here). The generic
/// fighter is of the MiG-29 class, so this is the limit its scenarios use when vectoring is on.
pub const MIG29OVT_NOZZLE_LIMIT_RAD: f64 = 15.0 * DEG;
/// Relative spool speed below which the data set's thrust curve is the windmilling branch.
pub const IDLE_SPOOL: f64 = 0.70;

fn section(
    lift_slope: f64,
    cn_max: f64,
    cd0: f64,
    k_i: f64,
    cm0: f64,
    onset_deg: f64,
    full_deg: f64,
) -> SectionParams<f64> {
    SectionParams {
        lift_slope_per_rad: lift_slope,
        normal_force_max: cn_max,
        drag_zero: cd0,
        induced_drag_factor: k_i,
        moment_zero: cm0,
        stall_onset_rad: onset_deg * DEG,
        stall_full_rad: full_deg * DEG,
        // Reversed flow (tail slide) separates early off a sharp trailing edge: estimate.
        reverse_onset_rad: 8.0 * DEG,
        reverse_full_rad: 25.0 * DEG,
        // Goman-Khrabrov times in c/V: estimate of the order identified for fighter
        // configurations (Goman & Khrabrov, J. Aircraft 31(5), 1994: tau1 ~ 10-20, tau2 ~ 2-5).
        tau1: 12.0,
        tau2: 4.0,
    }
}

fn conv_section<F: Real>(s: &SectionParams<f64>) -> SectionParams<F> {
    let f = F::from_f64;
    SectionParams {
        lift_slope_per_rad: f(s.lift_slope_per_rad),
        normal_force_max: f(s.normal_force_max),
        drag_zero: f(s.drag_zero),
        induced_drag_factor: f(s.induced_drag_factor),
        moment_zero: f(s.moment_zero),
        stall_onset_rad: f(s.stall_onset_rad),
        stall_full_rad: f(s.stall_full_rad),
        reverse_onset_rad: f(s.reverse_onset_rad),
        reverse_full_rad: f(s.reverse_full_rad),
        tau1: f(s.tau1),
        tau2: f(s.tau2),
    }
}

/// A horizontal strip (wing, tail, LERX) of streamwise chord `c` and width `dy` at (x, y, z),
/// quarter-chord line swept back by `sweep` (rad). Sweep tilts the chord axis toward the tip.
#[allow(clippy::too_many_arguments)]
fn horizontal<F: Real>(
    x: f64,
    y: f64,
    z: f64,
    c: f64,
    dy: f64,
    sweep: f64,
    sec: &SectionParams<f64>,
    gains: [f64; 3],
    downwash: (bool, bool),
) -> Strip<F> {
    let side = if y >= 0.0 { 1.0 } else { -1.0 };
    Strip {
        position_m: from_f64([x, y, z]),
        chord_m: F::from_f64(c * libm::cos(sweep)),
        area_m2: F::from_f64(c * dy),
        chord_axis: from_f64([libm::cos(sweep), side * libm::sin(sweep), 0.0]),
        normal_axis: from_f64([0.0, 0.0, 1.0]),
        incidence_rad: F::ZERO,
        controls: ControlGains {
            elevator: F::from_f64(gains[0]),
            aileron: F::from_f64(gains[1]),
            rudder: F::from_f64(gains[2]),
        },
        makes_downwash: downwash.0,
        in_downwash: downwash.1,
        shielded: false,
        section: conv_section(sec),
    }
}

#[allow(clippy::too_many_arguments)]
/// A vertical fin strip at (x, y, z), quarter-chord line swept back by `sweep` going up.
fn vertical<F: Real>(
    x: f64,
    y: f64,
    z: f64,
    c: f64,
    dz: f64,
    sweep: f64,
    sec: &SectionParams<f64>,
    rudder_gain: f64,
) -> Strip<F> {
    Strip {
        position_m: from_f64([x, y, z]),
        chord_m: F::from_f64(c * libm::cos(sweep)),
        area_m2: F::from_f64(c * dz),
        chord_axis: from_f64([libm::cos(sweep), 0.0, -libm::sin(sweep)]),
        normal_axis: from_f64([0.0, 1.0, 0.0]),
        incidence_rad: F::ZERO,
        controls: ControlGains {
            elevator: F::ZERO,
            aileron: F::ZERO,
            rudder: F::from_f64(rudder_gain),
        },
        makes_downwash: false,
        in_downwash: false,
        shielded: true,
        section: conv_section(sec),
    }
}

/// The generic agile fighter (no stores attached by default: `stores_attached = 0`; the four
/// wing pylons carry 500 kg stores for the release cases).
pub fn generic_fighter<F: Real>() -> AircraftData<F> {
    // Wing section, normal to the quarter-chord line. Lift slope: the Helmbold/DATCOM 3-D
    // slope of an A = 3.4, 36 deg wing (about 3.3 /rad) divided by cos(sweep), because simple
    // sweep theory multiplies the section slope by cos(sweep) again: estimate. Stall onset
    // and full separation: estimate, chosen for the critical alpha of about 25-28 deg
    // published for the MiG-29 and a gradual, vortex-dominated lift roll-off.
    // cn_max 1.3: normal force of a low-aspect-ratio flat plate at 90 deg (Hoerner,
    // Fluid-Dynamic Drag, ch. 3: 1.17-1.3 for A = 1-5). Induced factor 1 / (pi A e), e = 0.8.
    let wing = section(
        3.3 / libm::cos(WING_SWEEP_C4_RAD),
        1.3,
        0.007,
        0.117,
        -0.02,
        22.0,
        60.0,
    );
    // LERX: slender delta (A about 1): attached slope about pi A / 2 plus vortex lift
    // (Polhamus); vortex breakdown past 35-65 deg: estimate.
    let lerx = section(3.0, 1.2, 0.0, 0.0, 0.0, 35.0, 65.0);
    // Horizontal tail (all-moving stabilator, A about 3, 40 deg sweep): estimate.
    let tail = section(3.8, 1.2, 0.008, 0.12, 0.0, 16.0, 60.0);
    // Twin fins (A about 1.6 each, 40 deg sweep): estimate.
    let fin = section(3.0, 1.2, 0.008, 0.2, 0.0, 18.0, 45.0);

    let sweep = WING_SWEEP_C4_RAD;
    let (y_in, y_tip) = (0.6, WING_SPAN_M / 2.0);
    let n_wing = 3;
    let dy = (y_tip - y_in) / n_wing as f64;
    let chord = |y: f64| ROOT_CHORD_M - (ROOT_CHORD_M - TIP_CHORD_M) * y / y_tip;
    // Spanwise station of the mean aerodynamic chord: (b/6)(1 + 2l)/(1 + l).
    let y_mac = WING_SPAN_M / 6.0 * 1.5 / 1.25;
    // Quarter chord of the MAC 0.05 m aft of the nominal cg: estimate, giving a neutral to
    // slightly unstable aircraft at low and moderate alpha (relaxed static stability, as on
    // the MiG-29 and F-16).
    let x_mac = -0.05;
    let mut strips = [horizontal::<F>(
        0.0,
        1.0,
        0.0,
        1.0,
        1.0,
        0.0,
        &wing,
        [0.0; 3],
        (false, false),
    ); MAX_STRIPS];
    let mut n = 0;
    let mut push = |s: Strip<F>| {
        if let Some(slot) = strips.get_mut(n) {
            *slot = s;
        }
        n += 1;
    };
    for side in [-1.0, 1.0] {
        for k in 0..n_wing {
            let y = y_in + (k as f64 + 0.5) * dy;
            let x = x_mac - (y - y_mac) * libm::tan(sweep);
            // Outboard strip carries the aileron (flap effectiveness 0.45 for a 25 % chord
            // flap, thin-aerofoil theory): estimate. Left wing trailing edge down for a
            // positive (right-roll) aileron.
            let ail = if k == n_wing - 1 { -0.45 * side } else { 0.0 };
            // Swept wings stall from the tip: onset 26, 20, 14 deg from root to tip, so that
            // the lift lost aft of the cg pitches the aircraft up at moderate alpha
            // (estimate; the classic swept-wing pitch-up).
            let mut sec = wing;
            sec.stall_onset_rad = [26.0, 20.0, 14.0][k] * DEG;
            sec.stall_full_rad = [62.0, 56.0, 48.0][k] * DEG;
            push(horizontal(
                x,
                side * y,
                0.1,
                chord(y),
                dy,
                sweep,
                &sec,
                [0.0, ail, 0.0],
                (true, false),
            ));
        }
    }
    // LERX: two strips of 4.4 m^2 each 3.8 m ahead of the cg (MiG-29 LERX planform: estimate).
    for side in [-1.0, 1.0] {
        push(horizontal(
            3.8,
            side * 0.9,
            0.0,
            4.0,
            1.1,
            0.0,
            &lerx,
            [0.0; 3],
            (false, false),
        ));
    }
    // Horizontal tail: public total area 7.05 m^2 (span 7.78 m); quarter chord 6.0 m aft of
    // the cg (estimate from drawings). All-moving: elevator gain 1; differential 0.35 of the
    // aileron command for roll (estimate).
    for side in [-1.0, 1.0] {
        push(horizontal(
            -6.0,
            side * 2.6,
            0.0,
            1.8,
            1.95,
            40.0 * DEG,
            &tail,
            [1.0, -0.35 * side, 0.0],
            (false, true),
        ));
    }
    // Twin fins: public total area 10.1 m^2; 1.8 m above and 5.3 m aft of the cg (estimate).
    // Rudder effectiveness 0.5 (estimate).
    for side in [-1.0, 1.0] {
        push(vertical(
            -5.3,
            side * 1.6,
            -1.8,
            1.9,
            2.66,
            40.0 * DEG,
            &fin,
            0.5,
        ));
    }

    // Fuselage stations (plan and side areas from drawings, cross-flow drag of a rounded
    // section 1.1: estimate). Axial drag area: total CD0 of about 0.022 (estimate for the
    // class) minus the strips' profile drag.
    let st = |x: f64, plan: f64, side: f64| BodyStation {
        position_m: from_f64([x, 0.0, 0.0]),
        plan_area_m2: F::from_f64(plan),
        side_area_m2: F::from_f64(side),
        crossflow_drag: F::from_f64(1.1),
    };
    let mut stations = [BodyStation::default(); MAX_STATIONS];
    stations[0] = st(6.5, 5.0, 3.5);
    stations[1] = st(2.5, 6.0, 4.0);
    stations[2] = st(-2.5, 8.0, 5.0);
    stations[3] = st(-6.5, 3.0, 3.0);

    // Inertia: the F-16 values of Stevens & Lewis (m = 9295 kg, Ixx 12 875, Iyy 75 674,
    // Izz 85 552, Ixz 1331 kg m^2) scaled by the mass ratio and the squared span and length
    // ratios (11.36/9.45, 17.3/15.0): estimate.
    let (ixx, iyy, izz, ixz) = (26_900.0, 146_000.0, 171_000.0, 2_000.0);
    let f = F::from_f64;
    let basic = BasicMass {
        mass_kg: f(MASS_KG),
        cg_m: [F::ZERO; 3],
        inertia_kg_m2: [
            [f(ixx), F::ZERO, f(-ixz)],
            [F::ZERO, f(iyy), F::ZERO],
            [f(-ixz), F::ZERO, f(izz)],
        ],
        // Internal fuel on board: half of the public internal capacity of about 3 500 kg
        // (MiG-29 9.12: 4 365 l at 0.8 kg/l), consistent with MASS_KG above.
        fuel_kg: f(1_750.0),
    };
    // Four wing pylons with 500 kg stores (FAB-500-class bomb: public mass class), drag area
    // 0.12 m^2 each (estimate). Order as the seed's cases: left outer, left inner,
    // right outer, right inner.
    let store = |x: f64, y: f64| Store {
        mass_kg: f(500.0),
        position_m: from_f64([x, y, 0.7]),
        drag_area_m2: f(0.12),
    };
    let mut stores = [store(0.0, 0.0); MAX_STORES];
    stores[0] = store(-0.9, -3.9);
    stores[1] = store(-0.3, -2.4);
    stores[2] = store(-0.9, 3.9);
    stores[3] = store(-0.3, 2.4);

    // Engines: two RD-33, 49.4 kN dry and 81.4 kN with afterburner each (public). Lumped:
    // F0(n) rises to 98.8 kN at n = 0.95 (full dry) and 162.8 kN at n = 1 (afterburner lumped
    // into the last 5 % of the lever; a simplification). Idle thrust and the shape between:
    // estimate.
    let engine = EngineParams {
        // Eq. 2.5: fuel flow 0.35 kg/s at idle to 7.0 kg/s with afterburner, both engines:
        // estimate (RD-33 dry SFC about 0.77 kg/(daN h), wet about 2.05).
        fuel_flow_kg_s: Curve::from_f64(&[0.0, 1.0], &[0.35, 7.0]),
        idle_fuel_flow_kg_s: f(0.35),
        idle_spool: f(IDLE_SPOOL),
        gain_per_kg_s: f((1.0 - IDLE_SPOOL) / (7.0 - 0.35)),
        // Spool time constants and transport delay: estimate (idle to full in about 4 s).
        tau0_s: f(0.1),
        tau1_s: f(0.3),
        tau2_s: f(1.0),
        thrust_n: Curve::from_f64(
            &[0.0, 0.5, IDLE_SPOOL, 0.8, 0.9, 0.95, 1.0],
            &[0.0, 0.0, 8.0e3, 30.0e3, 70.0e3, 98.8e3, 162.8e3],
        ),
        // Mach polynomial of Eq. 2.6 (ram recovery of an afterburning turbofan): estimate.
        mach_coefficients: [f(1.0), f(-0.25), f(0.45)],
        // Two rotors, about 30 kg m^2 each at 1150 rad/s: estimate.
        rotor_momentum_kg_m2_s: f(60_000.0),
        thrust_point_m: from_f64([-6.0, 0.0, 0.0]),
    };

    AircraftData {
        reference_area_m2: f(WING_AREA_M2),
        reference_chord_m: f(MAC_M),
        reference_span_m: f(WING_SPAN_M),
        basic_mass: basic,
        stores,
        store_count: 4,
        strips,
        strip_count: n.min(MAX_STRIPS),
        fuselage: Fuselage {
            stations,
            station_count: 4,
            axial_drag_area_m2: f(0.45),
        },
        engine,
        // Stabilator -35 / +15 deg, ailerons and rudder +-25 deg: estimate (public figures
        // for the MiG-29 stabilator vary between sources).
        limits: ControlLimits {
            elevator_rad: [f(-35.0 * DEG), f(15.0 * DEG)],
            aileron_rad: [f(-25.0 * DEG), f(25.0 * DEG)],
            rudder_rad: [f(-25.0 * DEG), f(25.0 * DEG)],
        },
        // Downwash at the tail 1.6 CL / (pi A) (elliptic far-field value 2 CL / (pi A), reduced
        // for a tail close to the wing plane): estimate.
        // Fins in the wake of the wing and forebody beyond about 25 deg alpha keep 30 % of
        // their dynamic pressure past 55 deg (the loss of directional stability and yaw
        // damping of fighters at high alpha that lets them spin): estimate.
        fin_shielding: super::Shielding {
            onset_rad: f(25.0 * DEG),
            full_rad: f(55.0 * DEG),
            factor_min: f(0.3),
        },
        downwash_per_lift_coefficient: f(
            1.6 / (core::f64::consts::PI * WING_SPAN_M * WING_SPAN_M / WING_AREA_M2)
        ),
        // No thrust vectoring in the basic data set (see [`MIG29OVT_NOZZLE_LIMIT_RAD`] for the
        // figure of the vectoring variant).
        thrust_vectoring: ThrustVectoring::default(),
    }
}
