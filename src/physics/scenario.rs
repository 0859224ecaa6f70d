//! The `bristle rod` scenario: one rod, its clamp (fixed or keyed motion), loads and an optional
//! canvas, in SI units. Parsed from JSON, validated (errors name the field), and run to a
//! [`RodRunResult`]. No I/O: the CLI reads the file and prints the result.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use super::{CanvasPlane, Environment, Material, Plasticity, Rod};
use crate::error::{BristleError, Result};

/// `until_rest` stops once every free vertex is slower than this, m/s.
pub const REST_SPEED_M_S: f64 = 1e-7;
/// Longest run accepted, in steps (duration / dt).
pub const MAX_STEPS: f64 = 1e8;
/// Most free segments accepted.
pub const MAX_SEGMENTS: usize = 100_000;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RodSpec {
    /// Free length from the clamp point to the tip, m.
    pub length_m: f64,
    /// Number of free segments.
    pub segments: usize,
    pub radius_m: f64,
    pub youngs_modulus_pa: f64,
    pub density_kg_m3: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClampPose {
    pub position_m: [f64; 3],
    /// The rod leaves the clamp tangent to this (normalised on use).
    pub direction: [f64; 3],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClampKey {
    pub t_s: f64,
    pub position_m: [f64; 3],
    pub direction: [f64; 3],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CanvasSpec {
    pub point_m: [f64; 3],
    /// Points to the side the rod lives on (normalised on use).
    pub normal: [f64; 3],
    #[serde(default)]
    pub friction: f64,
    /// Velocity of the canvas surface, m/s (a moving canvas drags the rod by friction).
    #[serde(default)]
    pub velocity_m_s: [f64; 3],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlasticitySpec {
    /// J/m^3.
    pub yield_energy_density: f64,
    /// 1/s.
    pub rate: f64,
}

/// A scenario file, as documented in `docs/PHYSICS.md`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub rod: RodSpec,
    pub clamp: ClampPose,
    #[serde(default)]
    pub gravity_m_s2: [f64; 3],
    /// Constant force on the tip vertex, fixed in direction, N.
    #[serde(default)]
    pub tip_force_n: [f64; 3],
    /// Given to every free vertex scaled by its distance from the clamp over the length.
    #[serde(default)]
    pub initial_velocity_m_s: [f64; 3],
    #[serde(default)]
    pub canvas: Option<CanvasSpec>,
    /// Clamp poses, linearly interpolated (held before the first and after the last key).
    #[serde(default)]
    pub clamp_motion: Vec<ClampKey>,
    /// Viscous force -c m v on each free vertex (v relative to the clamp), 1/s.
    #[serde(default)]
    pub damping_per_s: f64,
    #[serde(default)]
    pub plasticity: Option<PlasticitySpec>,
    pub dt_s: f64,
    pub duration_s: f64,
    /// Stop early once every free vertex is slower than `REST_SPEED_M_S`.
    #[serde(default)]
    pub until_rest: bool,
    /// Record the tip every this many steps (0 or absent: no trajectory).
    #[serde(default)]
    pub record_every: Option<u64>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrajectorySample {
    pub t_s: f64,
    pub tip_m: [f64; 3],
}

/// What `bristle rod` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RodRunResult {
    /// Tip position at the end, m.
    pub tip_m: [f64; 3],
    /// All vertex positions at the end (the two root particles first), m.
    pub positions_m: Vec<[f64; 3]>,
    /// Steps taken.
    pub steps: u64,
    /// Largest relative edge-length error over all steps.
    pub max_edge_strain: f64,
    /// Smallest signed distance of a free vertex above the canvas over all steps, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_canvas_distance_m: Option<f64>,
    /// Kinetic energy at the end, J.
    pub kinetic_energy_j: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<Vec<TrajectorySample>>,
}

fn v3(a: [f64; 3]) -> DVec3 {
    DVec3::from_array(a)
}

fn check(ok: bool, place: &str, message: &str) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(BristleError::input(message.to_string()).at(place.to_string()))
    }
}

fn check_finite3(a: [f64; 3], place: &str) -> Result<()> {
    check(a.iter().all(|c| c.is_finite()), place, "every component must be a finite number")
}

fn check_direction(a: [f64; 3], place: &str) -> Result<()> {
    check_finite3(a, place)?;
    check(v3(a).length() > 0.0, place, "must be a non-zero vector")
}

fn positive(v: f64, place: &str) -> Result<()> {
    check(v.is_finite() && v > 0.0, place, &format!("must be a positive finite number (got {v})"))
}

impl Scenario {
    /// Parses and validates scenario JSON; errors carry the JSON line/column or the field.
    pub fn from_json(bytes: &[u8]) -> Result<Scenario> {
        let scenario: Scenario = serde_json::from_slice(bytes).map_err(|e| {
            let text = e.to_string();
            let message = match text.rsplit_once(" at line ") {
                Some((m, _)) => m.to_string(),
                None => text,
            };
            BristleError::input(message).at(format!("line {}, column {}", e.line(), e.column()))
        })?;
        scenario.validate()?;
        Ok(scenario)
    }

    pub fn validate(&self) -> Result<()> {
        let r = &self.rod;
        positive(r.length_m, "rod.length_m")?;
        check(r.segments >= 1, "rod.segments", "must be at least 1")?;
        check(
            r.segments <= MAX_SEGMENTS,
            "rod.segments",
            &format!("at most {MAX_SEGMENTS} segments are supported"),
        )?;
        positive(r.radius_m, "rod.radius_m")?;
        positive(r.youngs_modulus_pa, "rod.youngs_modulus_pa")?;
        positive(r.density_kg_m3, "rod.density_kg_m3")?;
        check_finite3(self.clamp.position_m, "clamp.position_m")?;
        check_direction(self.clamp.direction, "clamp.direction")?;
        check_finite3(self.gravity_m_s2, "gravity_m_s2")?;
        check_finite3(self.tip_force_n, "tip_force_n")?;
        check_finite3(self.initial_velocity_m_s, "initial_velocity_m_s")?;
        if let Some(c) = &self.canvas {
            check_finite3(c.point_m, "canvas.point_m")?;
            check_direction(c.normal, "canvas.normal")?;
            check(c.friction.is_finite() && c.friction >= 0.0, "canvas.friction", "must be >= 0")?;
            check_finite3(c.velocity_m_s, "canvas.velocity_m_s")?;
        }
        let mut last_t = f64::NEG_INFINITY;
        for (k, key) in self.clamp_motion.iter().enumerate() {
            let place = |f: &str| format!("clamp_motion[{k}].{f}");
            check(key.t_s.is_finite(), &place("t_s"), "must be a finite number")?;
            check(key.t_s >= last_t, &place("t_s"), "keys must be in increasing time order")?;
            last_t = key.t_s;
            check_finite3(key.position_m, &place("position_m"))?;
            check_direction(key.direction, &place("direction"))?;
        }
        check(
            self.damping_per_s.is_finite() && self.damping_per_s >= 0.0,
            "damping_per_s",
            "must be >= 0",
        )?;
        if let Some(p) = &self.plasticity {
            check(
                p.yield_energy_density.is_finite() && p.yield_energy_density >= 0.0,
                "plasticity.yield_energy_density",
                "must be >= 0",
            )?;
            check(p.rate.is_finite() && p.rate >= 0.0, "plasticity.rate", "must be >= 0")?;
        }
        positive(self.dt_s, "dt_s")?;
        check(
            self.duration_s.is_finite() && self.duration_s >= 0.0,
            "duration_s",
            "must be a finite number >= 0",
        )?;
        check(
            self.duration_s / self.dt_s <= MAX_STEPS,
            "duration_s",
            &format!("more than {MAX_STEPS:e} steps of dt_s"),
        )?;
        Ok(())
    }

    /// Clamp position and unit direction at time `t_s`.
    pub fn clamp_at(&self, t_s: f64) -> (DVec3, DVec3) {
        let keys = &self.clamp_motion;
        let start = (v3(self.clamp.position_m), v3(self.clamp.direction).normalize());
        let pose = |k: &ClampKey| (v3(k.position_m), v3(k.direction).normalize());
        let (Some(first), Some(last)) = (keys.first(), keys.last()) else { return start };
        if t_s <= first.t_s {
            return pose(first);
        }
        if t_s >= last.t_s {
            return pose(last);
        }
        let k = keys.partition_point(|key| key.t_s <= t_s).clamp(1, keys.len() - 1);
        let (a, b) = (&keys[k - 1], &keys[k]);
        let span = b.t_s - a.t_s;
        let u = if span > 0.0 { (t_s - a.t_s) / span } else { 1.0 };
        let (pa, da) = pose(a);
        let (pb, db) = pose(b);
        let d = da.lerp(db, u).normalize_or_zero();
        (pa.lerp(pb, u), if d == DVec3::ZERO { da } else { d })
    }

    pub fn material(&self) -> Material {
        Material {
            youngs_modulus_pa: self.rod.youngs_modulus_pa,
            density_kg_m3: self.rod.density_kg_m3,
            radius_m: self.rod.radius_m,
        }
    }

    pub fn environment(&self) -> Environment {
        Environment {
            gravity_m_s2: v3(self.gravity_m_s2),
            canvas: self.canvas.as_ref().map(|c| CanvasPlane {
                point_m: v3(c.point_m),
                normal: v3(c.normal).normalize(),
                friction: c.friction,
                velocity_m_s: v3(c.velocity_m_s),
            }),
            damping_per_s: self.damping_per_s,
            tip_force_n: v3(self.tip_force_n),
            plasticity: self
                .plasticity
                .as_ref()
                .map(|p| Plasticity { yield_energy_density: p.yield_energy_density, rate: p.rate }),
        }
    }

    /// The rod at t = 0, with its initial velocity.
    pub fn initial_rod(&self) -> Result<Rod> {
        let (clamp, dir) = (v3(self.clamp.position_m), v3(self.clamp.direction));
        let mut rod =
            Rod::straight(clamp, dir, self.rod.length_m, self.rod.segments, self.material())
                .map_err(|e| e.at("rod"))?;
        let v0 = v3(self.initial_velocity_m_s);
        let segments = self.rod.segments as f64;
        for i in 2..rod.positions().len() {
            rod.set_velocity(i, v0 * ((i - 1) as f64 / segments));
        }
        Ok(rod)
    }

    /// Runs the scenario (validate first: `from_json` does).
    pub fn run(&self) -> Result<RodRunResult> {
        self.validate()?;
        let mut rod = self.initial_rod()?;
        let env = self.environment();
        let seg = self.rod.length_m / self.rod.segments as f64;
        let dt = self.dt_s;
        let total = (self.duration_s / dt - 1e-9).ceil().max(0.0) as u64;
        let record = self.record_every.filter(|&k| k > 0);
        let tip = |rod: &Rod| rod.positions()[rod.positions().len() - 1].to_array();
        let mut trajectory = record.map(|_| vec![TrajectorySample { t_s: 0.0, tip_m: tip(&rod) }]);
        let mut max_strain: f64 = 0.0;
        let mut min_distance = f64::INFINITY;
        let mut steps = 0;
        while steps < total {
            steps += 1;
            let t = steps as f64 * dt;
            let (clamp, dir) = self.clamp_at(t);
            rod.set_roots(clamp - dir * seg, clamp);
            rod.step(&env, dt);
            max_strain = max_strain.max(rod.max_edge_strain());
            if let Some(c) = &env.canvas {
                for x in &rod.positions()[2..] {
                    min_distance = min_distance.min(c.normal.dot(*x - c.point_m));
                }
            }
            if let (Some(k), Some(tr)) = (record, trajectory.as_mut()) {
                if steps % k == 0 {
                    tr.push(TrajectorySample { t_s: t, tip_m: tip(&rod) });
                }
            }
            if self.until_rest && rod.velocities()[2..].iter().all(|v| v.length() < REST_SPEED_M_S)
            {
                break;
            }
        }
        if let (Some(c), true) = (&env.canvas, min_distance.is_infinite()) {
            for x in &rod.positions()[2..] {
                min_distance = min_distance.min(c.normal.dot(*x - c.point_m));
            }
        }
        Ok(RodRunResult {
            tip_m: tip(&rod),
            positions_m: rod.positions().iter().map(|x| x.to_array()).collect(),
            steps,
            max_edge_strain: max_strain,
            min_canvas_distance_m: env.canvas.map(|_| min_distance),
            kinetic_energy_j: rod.kinetic_energy_j(),
            trajectory,
        })
    }
}
