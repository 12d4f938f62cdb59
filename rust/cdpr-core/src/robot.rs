//! The robot description (cables, platform, gravity) and the platform pose.
//!
//! World frame z up, gravity `g` along −z. A pose is the position `p` of the platform reference
//! point and a rotation vector `φ` (R = exp([φ]×)); attachment `b_i` (platform frame) sits at
//! `B_i = p + R b_i` in the world. Wrenches on the platform are (force, moment about `p`).

use crate::error::{check_finite, check_non_negative, check_positive, CdprError};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3, Vector6};

/// Relative asymmetry of a platform inertia tolerated by [`Robot::new`] (rounding of a
/// symmetric matrix written in a file).
pub const INERTIA_SYMMETRY_RTOL: f64 = 1e-9;

/// One cable of a robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotCable {
    /// Exit point A (pulley), world frame [m].
    pub exit_point: Vector3<f64>,
    /// Attachment b, platform frame [m] (zero for a point platform).
    pub attachment: Vector3<f64>,
    /// Mass per unstrained length `ρ` [kg/m].
    pub density: f64,
    /// Weight per unstrained length `ρ g` [N/m]: computed by [`Robot::new`] from `density`
    /// and the robot's gravity (a value given here is replaced).
    pub weight: f64,
    /// Axial rigidity EA [N].
    pub ea: f64,
    /// Minimum admissible tension at the platform [N].
    pub tension_min: f64,
    /// Maximum admissible tension at the exit point [N] (may be +∞).
    pub tension_max: f64,
}

/// The platform: a rigid body (6 DOF) or a point mass (3 DOF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Platform {
    /// True for a rigid 6-DOF platform, false for a 3-DOF point mass.
    pub rigid: bool,
    /// Mass [kg].
    pub mass: f64,
    /// Centre of mass, platform frame [m].
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, platform frame [kg m²].
    pub inertia: Matrix3<f64>,
}

/// A cable robot, validated on construction and immutable afterwards.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    cables: Vec<RobotCable>,
    names: Vec<String>,
    platform: Platform,
    gravity: f64,
}

fn check_vec(field: &str, v: &Vector3<f64>) -> Result<(), CdprError> {
    for k in 0..3 {
        check_finite(field, v[k])?;
    }
    Ok(())
}

impl Robot {
    /// Build and validate a robot.
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] naming the field (`cables[i].ea`, `platform.mass`, …).
    pub fn new(
        mut cables: Vec<RobotCable>,
        platform: Platform,
        gravity: f64,
    ) -> Result<Self, CdprError> {
        if cables.is_empty() {
            return Err(CdprError::invalid("cables", 0.0, "a robot needs cables"));
        }
        check_non_negative("gravity", gravity)?;
        for (i, c) in cables.iter().enumerate() {
            let f = |name: &str| format!("cables[{i}].{name}");
            check_vec(&f("exit_point"), &c.exit_point)?;
            check_vec(&f("attachment"), &c.attachment)?;
            check_non_negative(&f("linear_density"), c.density)?;
            check_positive(&f("ea"), c.ea)?;
            check_non_negative(&f("tension_min"), c.tension_min)?;
            if c.tension_max.is_nan() || c.tension_max <= c.tension_min {
                return Err(CdprError::invalid(
                    f("tension_max"),
                    c.tension_max,
                    "must exceed tension_min",
                ));
            }
            if !platform.rigid && c.attachment != Vector3::zeros() {
                return Err(CdprError::invalid(
                    f("attachment"),
                    c.attachment.amax(),
                    "a point platform has all attachments at its reference point",
                ));
            }
        }
        check_positive("platform.mass", platform.mass)?;
        check_vec("platform.center_of_mass", &platform.com)?;
        for v in platform.inertia.iter() {
            check_finite("platform.inertia", *v)?;
        }
        if platform.rigid {
            // A rigid platform needs a symmetric positive definite inertia: a singular one has
            // no rotational mass and no natural frequencies.
            let i = &platform.inertia;
            let scale = i.amax().max(f64::MIN_POSITIVE);
            if (i - i.transpose()).amax() > INERTIA_SYMMETRY_RTOL * scale || i.cholesky().is_none()
            {
                return Err(CdprError::invalid(
                    "platform.inertia",
                    i.symmetric_eigenvalues().min(),
                    "a rigid platform needs a symmetric positive definite inertia",
                ));
            }
        }
        check_non_negative("gravity", gravity)?;
        for c in &mut cables {
            c.weight = c.density * gravity;
        }
        Ok(Robot {
            names: (0..cables.len()).map(|i| i.to_string()).collect(),
            cables,
            platform,
            gravity,
        })
    }

    /// Build and validate a robot from per-cable columns: exit points and attachments `(m, 3)`
    /// row-major, linear densities [kg/m], axial rigidities [N] and tension bounds [N] `(m,)`.
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] for columns of inconsistent lengths, or as [`Robot::new`].
    #[allow(clippy::too_many_arguments)]
    pub fn from_columns(
        exit_points: &[f64],
        attachments: &[f64],
        density: &[f64],
        ea: &[f64],
        tension_min: &[f64],
        tension_max: &[f64],
        platform: Platform,
        gravity: f64,
    ) -> Result<Self, CdprError> {
        let m = density.len();
        for (name, len, want) in [
            ("exit_points", exit_points.len(), 3 * m),
            ("attachments", attachments.len(), 3 * m),
            ("ea", ea.len(), m),
            ("tension_min", tension_min.len(), m),
            ("tension_max", tension_max.len(), m),
        ] {
            if len != want {
                return Err(CdprError::invalid(
                    name,
                    len as f64,
                    format!("expected {want} numbers for {m} cables"),
                ));
            }
        }
        let cables = (0..m)
            .map(|i| RobotCable {
                exit_point: Vector3::from_column_slice(&exit_points[3 * i..3 * i + 3]),
                attachment: Vector3::from_column_slice(&attachments[3 * i..3 * i + 3]),
                density: density[i],
                weight: 0.0,
                ea: ea[i],
                tension_min: tension_min[i],
                tension_max: tension_max[i],
            })
            .collect();
        Robot::new(cables, platform, gravity)
    }

    /// The same robot with cable names (used in error messages; default: the indices).
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] naming `cable_names` when the count differs from the
    /// number of cables.
    pub fn with_names(mut self, names: Vec<String>) -> Result<Self, CdprError> {
        if names.len() != self.cables.len() {
            return Err(CdprError::invalid(
                "cable_names",
                names.len() as f64,
                format!("expected {} names, one per cable", self.cables.len()),
            ));
        }
        self.names = names;
        Ok(self)
    }

    /// The cable names (the indices as text unless given by [`Robot::with_names`]).
    #[must_use]
    pub fn cable_names(&self) -> &[String] {
        &self.names
    }

    /// `cable 'NAME'`: how messages refer to cable `i`.
    #[must_use]
    pub fn cable_label(&self, i: usize) -> String {
        match self.names.get(i) {
            Some(name) => format!("cable '{name}'"),
            None => format!("cable {i}"),
        }
    }

    /// The cables.
    #[must_use]
    pub fn cables(&self) -> &[RobotCable] {
        &self.cables
    }

    /// The platform.
    #[must_use]
    pub fn platform(&self) -> &Platform {
        &self.platform
    }

    /// Gravity [m/s²], along −z.
    #[must_use]
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Number of cables.
    #[must_use]
    pub fn m(&self) -> usize {
        self.cables.len()
    }

    /// Degrees of freedom of the platform (6 or 3).
    #[must_use]
    pub fn dof(&self) -> usize {
        if self.platform.rigid {
            6
        } else {
            3
        }
    }

    /// A length scale of the robot [m] (largest distance of an exit point from the origin of
    /// the exit-point cloud), used to make moments commensurate with forces.
    pub fn length_scale(&self) -> f64 {
        let c = self
            .cables
            .iter()
            .fold(Vector3::zeros(), |acc, c| acc + c.exit_point)
            / self.m() as f64;
        self.cables
            .iter()
            .map(|k| (k.exit_point - c).norm())
            .fold(0.0, f64::max)
            .max(1e-3)
    }
}

/// Rotation from a rotation vector (exact for all angles, stable near zero).
#[must_use]
pub fn exp_so3(phi: &Vector3<f64>) -> Rotation3<f64> {
    UnitQuaternion::from_scaled_axis(*phi).to_rotation_matrix()
}

/// Rotation vector of a rotation (via the quaternion and `atan2`: stable near 0 and π).
#[must_use]
pub fn log_so3(r: &Rotation3<f64>) -> Vector3<f64> {
    let q = UnitQuaternion::from_rotation_matrix(r);
    let (w, v) = (q.w, q.imag());
    let (w, v) = if w < 0.0 { (-w, -v) } else { (w, v) };
    let s = v.norm();
    if s < 1e-300 {
        return 2.0 * v;
    }
    let angle = 2.0 * s.atan2(w);
    v * (angle / s)
}

/// Platform pose: position of the reference point and orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Position of the reference point, world frame [m].
    pub position: Vector3<f64>,
    /// Orientation (platform to world).
    pub rotation: Rotation3<f64>,
}

impl Pose {
    /// Pose from a position and a rotation vector [rad].
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] naming `position` or `rotation` if not finite.
    pub fn new(position: Vector3<f64>, rotation_vector: Vector3<f64>) -> Result<Self, CdprError> {
        check_vec("position", &position)?;
        check_vec("rotation", &rotation_vector)?;
        Ok(Pose {
            position,
            rotation: exp_so3(&rotation_vector),
        })
    }

    /// Pose from `[x, y, z, rx, ry, rz]` (position [m], rotation vector [rad]); errors name
    /// `{field}.position` or `{field}.rotation`.
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] for a slice that is not 6 long or non-finite values.
    pub fn from_slice(field: &str, values: &[f64]) -> Result<Self, CdprError> {
        if values.len() != 6 {
            return Err(CdprError::invalid(
                field,
                values.len() as f64,
                "expected 6 numbers [x, y, z, rx, ry, rz]",
            ));
        }
        let v = |k: usize| Vector3::new(values[k], values[k + 1], values[k + 2]);
        Pose::new(v(0), v(3)).map_err(|e| match e {
            CdprError::InvalidInput {
                field: f,
                value,
                reason,
            } => CdprError::InvalidInput {
                field: format!("{field}.{f}"),
                value,
                reason,
            },
            other => other,
        })
    }

    /// `[x, y, z, rx, ry, rz]`: position [m] and rotation vector [rad].
    #[must_use]
    pub fn to_array(&self) -> [f64; 6] {
        let (p, r) = (self.position, self.rotation_vector());
        [p[0], p[1], p[2], r[0], r[1], r[2]]
    }

    /// Rotation vector of the orientation [rad].
    #[must_use]
    pub fn rotation_vector(&self) -> Vector3<f64> {
        log_so3(&self.rotation)
    }

    /// Apply a small increment: `p += dp`, `R ← exp([dθ]×) R` (dθ about world axes).
    #[must_use]
    pub fn increment(&self, dp: &Vector3<f64>, dtheta: &Vector3<f64>) -> Pose {
        Pose {
            position: self.position + dp,
            rotation: exp_so3(dtheta) * self.rotation,
        }
    }

    /// Pose error against `nominal`: (position difference, rotation vector of R Rdᵀ).
    #[must_use]
    pub fn error(&self, nominal: &Pose) -> Vector6<f64> {
        let dp = self.position - nominal.position;
        let dr = log_so3(&(self.rotation * nominal.rotation.inverse()));
        Vector6::new(dp[0], dp[1], dp[2], dr[0], dr[1], dr[2])
    }
}

/// Skew-symmetric matrix `[v]×` (`[v]× w = v × w`).
#[must_use]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v[2], v[1], v[2], 0.0, -v[0], -v[1], v[0], 0.0)
}

/// The bundled example robots (docs/examples.md), for tests and benches.
pub mod examples {
    use super::{Platform, Robot, RobotCable};
    use nalgebra::{Matrix3, Vector3};

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    /// R8 (`examples/r8.toml`) with cable density `rho` [kg/m] (0.1 in the example file).
    ///
    /// # Panics
    /// For a negative or non-finite `rho` (the robot is otherwise a valid constant).
    #[must_use]
    pub fn r8(rho: f64) -> Robot {
        let a = [
            v(-2.0, -1.8, 3.0),
            v(-1.8, -2.0, 3.0),
            v(1.8, -2.0, 3.0),
            v(2.0, -1.8, 3.0),
            v(2.0, 1.8, 3.0),
            v(1.8, 2.0, 3.0),
            v(-1.8, 2.0, 3.0),
            v(-2.0, 1.8, 3.0),
        ];
        let h = 0.15;
        let b = [
            v(-h, -h, h),
            v(-h, -h, -h),
            v(h, -h, -h),
            v(h, -h, h),
            v(h, h, h),
            v(h, h, -h),
            v(-h, h, -h),
            v(-h, h, h),
        ];
        let cables = a
            .iter()
            .zip(b.iter())
            .map(|(a, b)| RobotCable {
                exit_point: *a,
                attachment: *b,
                density: rho,
                weight: 0.0,
                ea: 1e5,
                tension_min: 1.0,
                tension_max: 1e4,
            })
            .collect();
        let platform = Platform {
            rigid: true,
            mass: 10.0,
            com: Vector3::zeros(),
            inertia: Matrix3::identity() * 0.15,
        };
        Robot::new(cables, platform, 9.81).unwrap()
    }

    /// CoGiRo (`examples/cogiro.toml`; Gouttefarde et al. 2015): steel Ø 4 mm, E = 100 GPa
    /// on A = 8.2051e-6 m².
    ///
    /// # Panics
    /// Never: the robot is a valid constant.
    #[must_use]
    pub fn cogiro() -> Robot {
        let a = [
            v(-7.1775, -5.4361, 5.3911),
            v(-7.4594, -5.1504, 5.3999),
            v(-7.3911, 5.1940, 5.3976),
            v(-7.1026, 5.4753, 5.4094),
            v(7.2398, 5.3759, 5.4093),
            v(7.5208, 5.0851, 5.4200),
            v(7.4461, -5.2539, 5.3874),
            v(7.1608, -5.5342, 5.3973),
        ];
        let b = [
            v(0.5032, -0.4928, 0.0),
            v(-0.5097, 0.3508, 0.9976),
            v(-0.5032, -0.2700, 0.0),
            v(0.4960, 0.3561, 0.9996),
            v(-0.5032, 0.4928, 0.0),
            v(0.4998, -0.3404, 0.9991),
            v(0.5021, 0.2750, -0.0007),
            v(-0.5045, -0.3463, 0.9976),
        ];
        let cables = a
            .iter()
            .zip(b.iter())
            .map(|(a, b)| RobotCable {
                exit_point: *a,
                attachment: *b,
                density: 0.064,
                weight: 0.0,
                ea: 100e9 * 8.2051e-6,
                tension_min: 100.0,
                tension_max: 5000.0,
            })
            .collect();
        let platform = Platform {
            rigid: true,
            mass: 91.058,
            com: v(-0.034, -0.013, 0.264),
            inertia: Matrix3::new(
                36.598, -0.453, 3.012, -0.453, 35.982, -1.539, 3.012, -1.539, 25.439,
            ),
        };
        Robot::new(cables, platform, 9.81).unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rigid_platform_needs_a_positive_definite_inertia() {
        let good = examples::r8(0.1);
        let cables = good.cables().to_vec();
        for inertia in [
            Matrix3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 0.0)),
            Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0)),
            Matrix3::new(1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        ] {
            let platform = Platform {
                inertia,
                ..*good.platform()
            };
            let err = Robot::new(cables.clone(), platform, 9.81).unwrap_err();
            assert!(
                matches!(&err, CdprError::InvalidInput { field, .. } if field == "platform.inertia"),
                "{err}"
            );
        }
        // A point platform has no inertia to check.
        let point = Platform {
            rigid: false,
            inertia: Matrix3::zeros(),
            ..*good.platform()
        };
        let at_p: Vec<RobotCable> = cables
            .iter()
            .map(|c| RobotCable {
                attachment: Vector3::zeros(),
                ..*c
            })
            .collect();
        assert!(Robot::new(at_p, point, 9.81).is_ok());
    }

    #[test]
    fn exp_log_round_trip_small_and_large_angles() {
        for phi in [
            Vector3::new(1e-12, -2e-12, 3e-13),
            Vector3::new(0.3, -0.2, 0.1),
            Vector3::new(0.0, 0.0, std::f64::consts::PI - 1e-9),
            Vector3::new(1.0, 1.0, -1.0),
        ] {
            let back = log_so3(&exp_so3(&phi));
            assert!(
                (back - phi).norm() <= 1e-12 * phi.norm().max(1.0),
                "{phi} -> {back}"
            );
        }
    }

    #[test]
    fn pose_error_of_an_increment_is_the_increment() {
        let p = Pose::new(Vector3::new(0.1, 0.2, 1.0), Vector3::new(0.2, -0.1, 0.3)).unwrap();
        let dp = Vector3::new(1e-4, -2e-4, 3e-4);
        let dt = Vector3::new(-1e-5, 2e-5, 1e-5);
        let e = p.increment(&dp, &dt).error(&p);
        assert!((e.fixed_rows::<3>(0) - dp).norm() < 1e-15);
        assert!((e.fixed_rows::<3>(3) - dt).norm() < 1e-15);
    }
}
