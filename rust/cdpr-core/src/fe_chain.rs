//! Lumped-mass finite-element chain of a sagging cable: the independent check of the DSM
//! (docs/dynamics.md#fe-chain).
//!
//! `n` straight elements between nodes on the exact static catenary profile (equal unstrained
//! arc lengths), each with the tangent stiffness `(EA/l0_e) n nᵀ + (T_e/l_e)(I − n nᵀ)` (T_e the
//! catenary tension at mid-element), masses `ρ l0_e` lumped at the nodes, node A clamped. At each
//! frequency the interior nodes are condensed onto B; the block LDLᵀ of the condensation also
//! gives the number of clamped-chain natural frequencies below ω (its J0), so the same
//! Wittrick–Williams search applies to the FE model, with axial inertia included.

use crate::catenary::State;
use crate::error::{try_with_capacity, CdprError};
use crate::state::CableStatics;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// One cable as a finite-element chain.
#[derive(Clone, Debug, PartialEq)]
pub struct FeCable {
    /// Element stiffness matrices (world frame), A to B.
    pub k: Vec<Matrix3<f64>>,
    /// Lumped nodal masses [kg]: interior nodes 1..n−1, then B.
    pub mass: Vec<f64>,
}

impl FeCable {
    /// Build the chain of `elements ≥ 1` elements from a statics solution of the cable.
    ///
    /// # Errors
    /// [`CdprError::InvalidInput`] for `elements == 0` or an invalid stored state.
    pub fn new(cs: &CableStatics, density: f64, elements: usize) -> Result<Self, CdprError> {
        if elements == 0 {
            return Err(CdprError::invalid(
                "elements",
                0.0,
                "need at least 1 element",
            ));
        }
        let st: State = cs.state()?;
        let l0 = cs.l0;
        // Profile points relative to A (only element directions and lengths matter).
        let point = |s: f64| -> Result<Vector3<f64>, CdprError> {
            let p = st.point_at(s.clamp(0.0, l0))?;
            Ok(cs.plane.to_world(p[0], p[1]))
        };
        let de = l0 / elements as f64;
        let mut k = try_with_capacity("elements", Some(elements))?;
        let mut prev = point(0.0)?;
        for e in 0..elements {
            let next = if e + 1 == elements {
                point(l0)?
            } else {
                point(de * (e + 1) as f64)?
            };
            let d = next - prev;
            let le = d.norm();
            let n = d / le;
            let smid = de * (e as f64 + 0.5);
            let v = st.fa + st.cable.weight * smid;
            let te = st.fx.hypot(v);
            let nn = n * n.transpose();
            k.push(nn * (cs.ea / de) + (Matrix3::identity() - nn) * (te / le));
            prev = next;
        }
        let mut mass = try_with_capacity("elements", Some(elements))?;
        mass.resize(elements, density * de);
        mass[elements - 1] = 0.5 * density * de; // B carries half an element
        Ok(FeCable { k, mass })
    }

    /// Condensed 3×3 dynamic stiffness at B (world frame) and the number of natural frequencies
    /// of the chain with both ends clamped below `omega`.
    #[must_use]
    pub fn condensed(&self, omega: f64) -> (Matrix3<f64>, u64) {
        let w2 = omega * omega;
        let n = self.k.len();
        let mut count: u64 = 0;
        // Interior nodes j = 1..n−1 between elements j−1 and j (0-based elements).
        let mut schur: Option<Matrix3<f64>> = None; // D_{j−1}^{-1} contribution carried as K_j D⁻¹ K_j
        for j in 1..n {
            let a = self.k[j - 1] + self.k[j] - Matrix3::identity() * (self.mass[j - 1] * w2);
            let d = match schur {
                Some(s) => a - s,
                None => a,
            };
            // One symmetric eigendecomposition gives both the pivot's negative count and its
            // inverse: the cofactor inverse lost the axial digits next to a resonance of the
            // leading nodes (pivots spanning EA/l to ~0), so the count could go up and then down
            // as ω rose past a pair of equal frequencies.
            let eig = SymmetricEigen::new((d + d.transpose()) * 0.5);
            count =
                count.saturating_add(eig.eigenvalues.iter().filter(|&&v| v < 0.0).count() as u64);
            let inv_diag = eig
                .eigenvalues
                .map(|v| if v == 0.0 { f64::INFINITY } else { 1.0 / v });
            let dinv =
                eig.eigenvectors * Matrix3::from_diagonal(&inv_diag) * eig.eigenvectors.transpose();
            // Coupling to the next node is −K_j: its Schur term K_j D⁻¹ K_j.
            schur = Some(self.k[j] * dinv * self.k[j]);
        }
        let a_b = self.k[n - 1] - Matrix3::identity() * (self.mass[n - 1] * w2);
        let kb = match schur {
            Some(s) => a_b - s,
            None => a_b,
        };
        (kb, count)
    }
}
