//! Everything held constant over one step, precomputed once per step, and the loads
//! (forces and moments) evaluated with it at each RK4 stage.
//!
//! Why this file exists: the strip sum is the whole cost of a step (four stages times every
//! strip). Over a step the centre of gravity, the strips' geometry, the control deflections,
//! the downwash and (in the unsteady mode) the separation states are constant, so every
//! product of them is formed once per step here, and a stage only does what depends on the
//! stage's velocity and rates.
//!
//! # Strip flow as two dot products
//! The local velocity of a strip at `r` (from the cg) is `v + w x r`; its in-plane components
//! are `a = e_c . (v + w x r) = e_c . v + (r x e_c) . w` and likewise `b` with `e_z`. The same
//! two vectors `r x e_c`, `r x e_z` give the strip's moment about the cg:
//! `r x (e_c f_c + e_z f_z) = (r x e_c) f_c + (r x e_z) f_z`. So a stage needs five
//! precomputed vectors per strip (`e_c`, `e_z`, `r x e_c`, `r x e_z`, chord times the span
//! axis `e_s = e_z x e_c`) and no cross product.
//!
//! # Section polar with a held separation state
//! With the separation variable `x` fixed over the step the section model of [`super::strip`]
//! collapses to four constants (`s`, `c` the sine and cosine of the section angle):
//! `cl = s c K1`, `cd = cd0 + s^2 (K2 c^2 + K3)`, `cm = K4 - cn (1 - c) / 4`,
//! `cn = cl c + cd s`, with `K1 = x k_a + (1 - x) cn_max`, `K2 = x k_i k_a^2`,
//! `K3 = (1 - x) cn_max`, `K4 = x cm0`: the same polynomial as
//! [`super::strip::SectionParams::coefficients`], regrouped. In the quasi-steady mode `x`
//! is `x0` of the stage's section angle, and the constants are formed at each stage.

// The per-stage passes index several parallel lane arrays with one counter: clearer than
// zipped iterators, and what the vectoriser wants.
#![allow(clippy::needless_range_loop)]

use super::atmosphere;
use super::eom;
use super::strip::SectionParams;
use super::vector::{self, Vec3};
use super::{fuselage::MAX_STATIONS, mass::MassProperties};
use super::{Aircraft, Controls, MAX_STRIPS, SPOOL, STATE_LEN};
use crate::flow::MIN_AIRSPEED_M_S;
use crate::real::Real;

/// A column of per-strip values (entries past the strip count are zero).
pub(crate) type Lanes<F> = [F; MAX_STRIPS];

/// The strips' constant geometry and section data, one array entry per strip (structure
/// of arrays, so that the per-stage loops run over plain arrays and vectorise); built once
/// in `Aircraft::new`. Entries past the data set's strip count are zero (no area, no load).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct StripGeom<F> {
    /// Chord axis components.
    pub ec: [Lanes<F>; 3],
    /// Normal axis components.
    pub ez: [Lanes<F>; 3],
    /// chord * e_s (e_s = e_z x e_c).
    pub es_c: [Lanes<F>; 3],
    /// p x e_c, p the strip position in the structural frame.
    pub pc: [Lanes<F>; 3],
    /// p x e_z.
    pub pz: [Lanes<F>; 3],
    /// Area (m^2).
    pub area: Lanes<F>,
    /// 1 for a strip in the wake at high alpha (fins), else 0.
    pub shielded: Lanes<F>,
    /// Zero-lift drag.
    pub cd0: Lanes<F>,
    /// Lift slope k_a.
    pub ka: Lanes<F>,
    /// Normal force of the separated section.
    pub cn_max: Lanes<F>,
    /// k_i k_a^2.
    pub ki_ka2: Lanes<F>,
    /// cm0.
    pub cm0: Lanes<F>,
    /// 1 / (tau1 c) of the separation lag (1/m; infinite for tau1 = 0: no lag).
    pub inv_tau1_chord: Lanes<F>,
}

impl<F: Real> StripGeom<F> {
    /// The columns of `strips` (at most MAX_STRIPS).
    pub(crate) fn new(strips: &[super::strip::Strip<F>]) -> Self {
        let z = [F::ZERO; MAX_STRIPS];
        let mut g = StripGeom {
            ec: [z; 3],
            ez: [z; 3],
            es_c: [z; 3],
            pc: [z; 3],
            pz: [z; 3],
            area: z,
            shielded: z,
            cd0: z,
            ka: z,
            cn_max: z,
            ki_ka2: z,
            cm0: z,
            inv_tau1_chord: z,
        };
        for (i, st) in strips.iter().take(MAX_STRIPS).enumerate() {
            let es = vector::scale(vector::cross(st.normal_axis, st.chord_axis), st.chord_m);
            let pc = vector::cross(st.position_m, st.chord_axis);
            let pz = vector::cross(st.position_m, st.normal_axis);
            for j in 0..3 {
                g.ec[j][i] = st.chord_axis[j];
                g.ez[j][i] = st.normal_axis[j];
                g.es_c[j][i] = es[j];
                g.pc[j][i] = pc[j];
                g.pz[j][i] = pz[j];
            }
            let sec = &st.section;
            g.area[i] = st.area_m2;
            g.shielded[i] = if st.shielded { F::ONE } else { F::ZERO };
            g.cd0[i] = sec.drag_zero;
            g.ka[i] = sec.lift_slope_per_rad;
            g.cn_max[i] = sec.normal_force_max;
            g.ki_ka2[i] = sec.induced_drag_factor * sec.lift_slope_per_rad * sec.lift_slope_per_rad;
            g.cm0[i] = sec.moment_zero;
            g.inv_tau1_chord[i] = F::ONE / (sec.tau1 * st.chord_m);
        }
        g
    }

    /// Polar constants of every lane at separations `x` (see the module doc).
    #[inline]
    fn polar(&self, x: &Lanes<F>, k: &mut [Lanes<F>; 4]) {
        for i in 0..MAX_STRIPS {
            let y = F::ONE - x[i];
            k[0][i] = x[i] * self.ka[i] + y * self.cn_max[i];
            k[1][i] = x[i] * self.ki_ka2[i];
            k[2][i] = y * self.cn_max[i];
            k[3][i] = x[i] * self.cm0[i];
        }
    }
}

/// The strips' step constants that depend on the cg, density, controls, downwash and
/// separation.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StripStep<F> {
    /// r x e_c (r from the cg).
    pub rc: [Lanes<F>; 3],
    /// r x e_z.
    pub rz: [Lanes<F>; 3],
    /// rho/2 * area.
    pub half_rho_area: Lanes<F>,
    /// Cosine of the section-angle shift (incidence, controls, downwash).
    pub cos_shift: Lanes<F>,
    /// Its sine.
    pub sin_shift: Lanes<F>,
    /// Polar constants K1..K4 for the held separation (formed per stage when quasi-steady).
    pub k: [Lanes<F>; 4],
}

/// Polar constants `[K1, K2, K3, K4]` of a section at separation `x` (see the module doc).
#[inline]
pub(crate) fn polar_constants<F: Real>(s: &SectionParams<F>, x: F) -> [F; 4] {
    let y = F::ONE - x;
    let ka = s.lift_slope_per_rad;
    [
        x * ka + y * s.normal_force_max,
        x * s.induced_drag_factor * ka * ka,
        y * s.normal_force_max,
        x * s.moment_zero,
    ]
}

/// Passes 4 and 5 of [`Aircraft::loads`] (all used lanes, vectorisable): each strip's
/// section loads f_c, f_z (force along e_c, e_z) and m_s (moment about e_s) from the flow
/// `[a, b, speed, sin, cos]` and the polar constants `k`, turned into its force and moment
/// about the cg (`parts`: the six components, one lane per strip).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn section_loads<F: Real>(
    geo: &StripGeom<F>,
    g: &StripStep<F>,
    k: &[[F; MAX_STRIPS]; 4],
    shield_m1: F,
    flow: [&[F; MAX_STRIPS]; 5],
    parts: &mut [[F; MAX_STRIPS]; 6],
    nl: usize,
) {
    let [a, b, sp, s, c] = flow;
    let quarter = F::from_f64(0.25);
    for i in 0..nl.min(MAX_STRIPS) {
        let (si, ci) = (s[i], c[i]);
        let cl = si * ci * k[0][i];
        let cd = geo.cd0[i] + si * si * (k[1][i] * ci * ci + k[2][i]);
        let cn = cl * ci + cd * si;
        let cm = k[3][i] - quarter * cn * (F::ONE - ci);
        let q = g.half_rho_area[i] * (F::ONE + geo.shielded[i] * shield_m1) * sp[i];
        // Lift is perpendicular to the in-plane flow, drag along it (see strip::load).
        let fc = q * (cl * b[i] - cd * a[i]);
        let fz = -q * (cl * a[i] + cd * b[i]);
        let ms = q * sp[i] * cm;
        for j in 0..3 {
            parts[j][i] = geo.ec[j][i] * fc + geo.ez[j][i] * fz;
            parts[j + 3][i] = g.rc[j][i] * fc + g.rz[j][i] * fz + geo.es_c[j][i] * ms;
        }
    }
}

/// Lanes in use for `n` strips, rounded up to pairs (unused lanes are zero and stay zero).
#[inline(always)]
fn lanes(n: usize) -> usize {
    (n + (n & 1)).min(MAX_STRIPS)
}

/// The strips' flow at one instant.
pub(crate) struct StripFlow<F> {
    /// In-plane velocity along the chord axis (m/s).
    pub a: Lanes<F>,
    /// Along the normal axis (m/s).
    pub b: Lanes<F>,
    /// In-plane speed (m/s).
    pub speed: Lanes<F>,
    /// Sine of the section angle.
    pub sin: Lanes<F>,
    /// Its cosine.
    pub cos: Lanes<F>,
    /// Smallest in-plane speed of the used strips.
    pub min_speed: F,
}

/// Sum of the lanes by halves: lanes i and i + 8, then i and i + 4, i + 2, i + 1.
#[inline(always)]
fn tree_sum<F: Real>(x: &[F; MAX_STRIPS]) -> F {
    let mut h = [F::ZERO; MAX_STRIPS / 2];
    for i in 0..MAX_STRIPS / 2 {
        h[i] = x[i] + x[i + MAX_STRIPS / 2];
    }
    let mut q = [F::ZERO; MAX_STRIPS / 4];
    for i in 0..MAX_STRIPS / 4 {
        q[i] = h[i] + h[i + MAX_STRIPS / 4];
    }
    (q[0] + q[2]) + (q[1] + q[3])
}

/// One fuselage station's step constants.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct StationStep<F> {
    /// Position from the cg.
    pub r: Vec3<F>,
    /// rho/2 C_dc A_side.
    pub k_side: F,
    /// rho/2 C_dc A_plan.
    pub k_plan: F,
}

/// Inputs held over one step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Held<F> {
    pub half_rho: F,
    pub inv_speed_of_sound: F,
    pub density_factor: F,
    pub quasi: bool,
    pub fuel_delayed_kg_s: F,
    pub norm_gain: F,
    pub shield_sines: (F, F),
    pub strip_count: usize,
    pub strips: StripStep<F>,
    pub station_count: usize,
    pub stations: [StationStep<F>; MAX_STATIONS],
    /// rho/2 (C_D A) of the axial fuselage drag.
    pub k_axial: F,
    /// Thrust point from the cg.
    pub thrust_arm: Vec3<F>,
    /// Unit thrust direction (body) when the data set vectors its thrust; `None`: +x body.
    pub thrust_direction: Option<Vec3<F>>,
}

/// Forces and moments at one state.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Loads<F> {
    pub force: Vec3<F>,
    pub moment: Vec3<F>,
    pub thrust: F,
    pub low_speed: bool,
}

impl<F: Real> Aircraft<F> {
    /// The step constants at state `x` (altitude), controls `c` (limited), tail downwash,
    /// delayed fuel flow, mass properties; `separation` = the held separation states, or
    /// `None` for the quasi-steady polar (x = x0 at every stage).
    pub(crate) fn held(
        &self,
        x: &[F; STATE_LEN],
        c: &Controls<F>,
        downwash: F,
        fuel_delayed: F,
        mass: &MassProperties<F>,
        separation: Option<&[F; MAX_STRIPS]>,
    ) -> Held<F> {
        let (atm, density_factor) = atmosphere::isa_with_thrust_lapse(-x[eom::POS + 2]);
        let half_rho = F::HALF * atm.density_kg_m3;
        let shifts = self.shifts(c, downwash);
        let n = self.strips().len();
        let geo = &self.geom;
        let cg = mass.cg_m;
        let z = [F::ZERO; MAX_STRIPS];
        let mut ss = StripStep {
            rc: [z; 3],
            rz: [z; 3],
            half_rho_area: z,
            cos_shift: [F::ONE; MAX_STRIPS],
            sin_shift: z,
            k: [z; 4],
        };
        // r x e = p x e - cg x e.
        for j in 0..3 {
            let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
            for i in 0..MAX_STRIPS {
                ss.rc[j][i] = geo.pc[j][i] - (cg[j1] * geo.ec[j2][i] - cg[j2] * geo.ec[j1][i]);
                ss.rz[j][i] = geo.pz[j][i] - (cg[j1] * geo.ez[j2][i] - cg[j2] * geo.ez[j1][i]);
            }
        }
        for i in 0..MAX_STRIPS {
            ss.half_rho_area[i] = half_rho * geo.area[i];
            (ss.cos_shift[i], ss.sin_shift[i]) = shifts[i];
        }
        if let Some(x) = separation {
            geo.polar(x, &mut ss.k);
        }
        let fus = &self.data.fuselage;
        let mut stations = [StationStep::default(); MAX_STATIONS];
        let ns = fus.station_count.min(MAX_STATIONS);
        for (o, st) in stations.iter_mut().zip(&fus.stations[..ns]) {
            let k = half_rho * st.crossflow_drag;
            *o = StationStep {
                r: vector::sub(st.position_m, mass.cg_m),
                k_side: k * st.side_area_m2,
                k_plan: k * st.plan_area_m2,
            };
        }
        Held {
            half_rho,
            inv_speed_of_sound: F::ONE / atm.speed_of_sound_m_s.max(F::ONE),
            density_factor,
            quasi: separation.is_none(),
            fuel_delayed_kg_s: fuel_delayed,
            norm_gain: F::ZERO,
            shield_sines: self.data.fin_shielding.sines(),
            strip_count: n,
            strips: ss,
            station_count: ns,
            stations,
            k_axial: half_rho * fus.axial_drag_area_m2,
            thrust_arm: vector::sub(self.data.engine.thrust_point_m, mass.cg_m),
            thrust_direction: self.data.thrust_vectoring.is_active().then(|| {
                self.data.thrust_vectoring.direction(
                    &self.data.limits,
                    c.elevator_rad,
                    c.rudder_rad,
                )
            }),
        }
    }

    /// The flow of every strip at body velocity `v` and rates `w` with the step constants.
    /// Below 1e-9 m/s the section angle's direction is meaningless (sine and cosine are then
    /// near 0) and the load, proportional to the speed, vanishes anyway.
    #[inline(always)]
    pub(crate) fn strip_flows(&self, h: &Held<F>, v: Vec3<F>, w: Vec3<F>) -> StripFlow<F> {
        let n = h.strip_count.min(MAX_STRIPS);
        let nl = lanes(n);
        let (g, geo) = (&h.strips, &self.geom);
        // Pass 1 (vectorisable): in-plane flow a, b.
        let mut a = [F::ZERO; MAX_STRIPS];
        let mut b = [F::ZERO; MAX_STRIPS];
        let mut sp = [F::ZERO; MAX_STRIPS];
        for i in 0..nl {
            a[i] = geo.ec[0][i] * v[0]
                + geo.ec[1][i] * v[1]
                + geo.ec[2][i] * v[2]
                + (g.rc[0][i] * w[0] + g.rc[1][i] * w[1] + g.rc[2][i] * w[2]);
            b[i] = geo.ez[0][i] * v[0]
                + geo.ez[1][i] * v[1]
                + geo.ez[2][i] * v[2]
                + (g.rz[0][i] * w[0] + g.rz[1][i] * w[1] + g.rz[2][i] * w[2]);
            sp[i] = a[i] * a[i] + b[i] * b[i];
        }
        // Pass 2 (the used strips): in-plane speed.
        let mut min_speed = F::from_f64(f64::MAX);
        for v2 in sp[..n].iter_mut() {
            *v2 = v2.sqrt();
            min_speed = min_speed.min(*v2);
        }
        // Pass 3 (vectorisable): sine and cosine of the section angle.
        let tiny = F::from_f64(1e-9);
        let mut s = [F::ZERO; MAX_STRIPS];
        let mut c = [F::ZERO; MAX_STRIPS];
        for i in 0..nl {
            let inv = F::ONE / sp[i].max(tiny);
            let (cb, sb) = (a[i] * inv, b[i] * inv);
            s[i] = sb * g.cos_shift[i] + cb * g.sin_shift[i];
            c[i] = cb * g.cos_shift[i] - sb * g.sin_shift[i];
        }
        StripFlow {
            a,
            b,
            speed: sp,
            sin: s,
            cos: c,
            min_speed,
        }
    }

    /// Aerodynamic and propulsive forces (body) and moments about the cg at state `x`.
    #[inline]
    pub(crate) fn loads(&self, x: &[F; STATE_LEN], h: &Held<F>) -> Loads<F> {
        let v = [x[eom::VEL], x[eom::VEL + 1], x[eom::VEL + 2]];
        let w = [x[eom::RATE], x[eom::RATE + 1], x[eom::RATE + 2]];
        let v_min = F::from_f64(MIN_AIRSPEED_M_S);
        let shield_m1 = self.data.fin_shielding.factor(v, h.shield_sines) - F::ONE;
        let n = h.strip_count.min(MAX_STRIPS);
        let g = &h.strips;
        let geo = &self.geom;
        let nl = lanes(n);
        let StripFlow {
            a,
            b,
            speed: sp,
            sin: s,
            cos: c,
            min_speed: min_sp,
        } = self.strip_flows(h, v, w);
        let mut parts = [[F::ZERO; MAX_STRIPS]; 6];
        if h.quasi {
            // Quasi-steady: the polar constants at x = x0 of this stage's section angle.
            let mut kq = [[F::ZERO; MAX_STRIPS]; 4];
            // Zipped and `get_mut`, not indexed: no bounds check, so no panic path in flight.
            let flows = s.iter().zip(c.iter());
            for (i, (st, (&si, &ci))) in self.strips().iter().zip(flows).enumerate().take(n) {
                let kk = polar_constants(&st.section, st.section.x0(si.atan2(ci)));
                for (row, v) in kq.iter_mut().zip(kk) {
                    if let Some(slot) = row.get_mut(i) {
                        *slot = v;
                    }
                }
            }
            section_loads(
                geo,
                g,
                &kq,
                shield_m1,
                [&a, &b, &sp, &s, &c],
                &mut parts,
                nl,
            );
        } else {
            section_loads(
                geo,
                g,
                &g.k,
                shield_m1,
                [&a, &b, &sp, &s, &c],
                &mut parts,
                nl,
            );
        }
        // Sums over the strips by a fixed pairwise tree (deterministic, vectorisable).
        // `each_ref().map`, not `from_fn(|j| .. parts[j])`: no bounds check, no panic path.
        let fm: [F; 6] = parts.each_ref().map(tree_sum);
        let mut f = [fm[0], fm[1], fm[2]];
        let mut m = [fm[3], fm[4], fm[5]];
        // Fuselage: axial drag at the cg, cross-flow drag at the stations (see fuselage).
        f[0] -= h.k_axial * v[0].abs() * v[0];
        let ns = h.station_count.min(MAX_STATIONS);
        for st in &h.stations[..ns] {
            let r = st.r;
            let vy = v[1] + w[2] * r[0] - w[0] * r[2];
            let vz = v[2] + w[0] * r[1] - w[1] * r[0];
            let vn = (vy * vy + vz * vz).sqrt();
            let fy = -st.k_side * vn * vy;
            let fz = -st.k_plan * vn * vz;
            f[1] += fy;
            f[2] += fz;
            m[0] += r[1] * fz - r[2] * fy;
            m[1] -= r[0] * fz;
            m[2] += r[0] * fy;
        }
        let speed = vector::norm(v);
        let eng = &self.data.engine;
        let thrust = eng.thrust(x[SPOOL], h.density_factor, speed * h.inv_speed_of_sound);
        let ta = h.thrust_arm;
        match h.thrust_direction {
            None => {
                f[0] += thrust;
                // ta x (thrust, 0, 0)
                m[1] += ta[2] * thrust;
                m[2] -= ta[1] * thrust;
            }
            Some(t) => {
                // Vectored: T t at the nozzle, moment ta x T t (see `vectoring`).
                let ft = vector::scale(t, thrust);
                f = vector::add(f, ft);
                m = vector::add(m, vector::cross(ta, ft));
            }
        }
        Loads {
            force: f,
            moment: m,
            thrust,
            low_speed: min_sp < v_min || speed < v_min,
        }
    }
}
