//! The factorisation the Goldfarb–Idnani method keeps of its active set.
//!
//! With `H = L Lᵀ` and the active normals `N_A = [n₁ … n_q]`, the QR
//! factorisation `L⁻¹ N_A = Q [R; 0]` gives `J = L⁻ᵀ Q`, so that
//!
//! ```text
//! J Jᵀ = H⁻¹,   J₁ᵀ N_A = R,   J₂ᵀ N_A = 0      (J = [J₁ J₂], J₁ the first q columns)
//! ```
//!
//! Adding or dropping a constraint updates `J` and `R` by Givens rotations in
//! `O(n²)` instead of refactorising.

use nalgebra::{RealField, SMatrix, SVector};

/// `J` and `R` for `q` active constraints.
pub(crate) struct ActiveFactor<T, const N: usize> {
    j: SMatrix<T, N, N>,
    r: SMatrix<T, N, N>,
    q: usize,
}

/// The rotation `[c s; −s c]` taking `(a, b)` to `(√(a² + b²), 0)`.
fn givens<T: RealField + Copy>(a: T, b: T) -> Option<(T, T)> {
    let h = a.hypot(b);
    (h > T::zero()).then(|| (a / h, b / h))
}

impl<T: RealField + Copy, const N: usize> ActiveFactor<T, N> {
    /// The empty active set: `J = L⁻ᵀ`.
    pub(crate) fn new(l: &SMatrix<T, N, N>) -> Option<Self> {
        let j = l.transpose().solve_upper_triangular(&SMatrix::identity())?;
        Some(Self { j, r: SMatrix::zeros(), q: 0 })
    }

    /// The number of active constraints.
    pub(crate) fn len(&self) -> usize {
        self.q
    }

    /// `d = Jᵀ n`.
    pub(crate) fn d(&self, n: &SVector<T, N>) -> SVector<T, N> {
        self.j.tr_mul(n)
    }

    /// `‖d₂‖`, how far `n` sticks out of the span of the active normals (metric `H⁻¹`).
    pub(crate) fn independence(&self, d: &SVector<T, N>) -> T {
        d.rows(self.q, N - self.q).norm()
    }

    /// The primal step `z = J₂ d₂`: the change of `x` that keeps the active
    /// constraints and moves `n x` at the rate `‖d₂‖²`.
    pub(crate) fn primal_direction(&self, d: &SVector<T, N>) -> SVector<T, N> {
        let mut z = SVector::<T, N>::zeros();
        for k in self.q..N {
            z.axpy(d[k], &self.j.column(k), T::one());
        }
        z
    }

    /// The dual step `r = R⁻¹ d₁` (first `q` entries): how fast the active
    /// multipliers fall as the new constraint's multiplier grows.
    pub(crate) fn dual_direction(&self, d: &SVector<T, N>) -> SVector<T, N> {
        let mut r = SVector::zeros();
        for i in (0..self.q).rev() {
            let tail: T = (i + 1..self.q).map(|k| self.r[(i, k)] * r[k]).fold(T::zero(), |s, v| s + v);
            r[i] = (d[i] - tail) / self.r[(i, i)];
        }
        r
    }

    /// Appends the constraint with `d = Jᵀ n`: rotates `d₂` onto its first
    /// entry and stores `d₁` with it as the new column of `R`.
    pub(crate) fn add(&mut self, mut d: SVector<T, N>) {
        for k in (self.q + 1..N).rev() {
            if let Some((c, s)) = givens(d[k - 1], d[k]) {
                d[k - 1] = c * d[k - 1] + s * d[k];
                d[k] = T::zero();
                self.rotate_j(k - 1, c, s);
            }
        }
        for i in 0..=self.q {
            self.r[(i, self.q)] = d[i];
        }
        self.q += 1;
    }

    /// Drops the constraint at position `k`: removes column `k` of `R` and
    /// restores its triangle with rotations of rows `(i, i + 1)`.
    pub(crate) fn remove(&mut self, k: usize) {
        for col in k..self.q - 1 {
            let next = self.r.column(col + 1).into_owned();
            self.r.set_column(col, &next);
        }
        self.r.column_mut(self.q - 1).fill(T::zero());
        self.q -= 1;
        for i in k..self.q {
            if let Some((c, s)) = givens(self.r[(i, i)], self.r[(i + 1, i)]) {
                for col in i..self.q {
                    let (a, b) = (self.r[(i, col)], self.r[(i + 1, col)]);
                    self.r[(i, col)] = c * a + s * b;
                    self.r[(i + 1, col)] = c * b - s * a;
                }
                self.r[(i + 1, i)] = T::zero();
                self.rotate_j(i, c, s);
            }
        }
    }

    /// The minimiser on the active set, `x = −J₂ J₂ᵀ f + J₁ w`, and its
    /// multipliers `u = R⁻¹ (w + J₁ᵀ f)`, where `Rᵀ w = b_A` (constraints
    /// `n x ≥ b` held with equality, `H x + f = N_A u`).
    pub(crate) fn minimiser(&self, f: &SVector<T, N>, b: &SVector<T, N>) -> (SVector<T, N>, SVector<T, N>) {
        let mut w = SVector::<T, N>::zeros();
        for i in 0..self.q {
            let head: T = (0..i).map(|k| self.r[(k, i)] * w[k]).fold(T::zero(), |s, v| s + v);
            w[i] = (b[i] - head) / self.r[(i, i)];
        }
        let jf = self.j.tr_mul(f);
        let mut x = SVector::<T, N>::zeros();
        for k in 0..N {
            let weight = if k < self.q { w[k] } else { -jf[k] };
            x.axpy(weight, &self.j.column(k), T::one());
        }
        let mut y = w;
        for k in 0..self.q {
            y[k] += jf[k];
        }
        (x, self.dual_direction(&y))
    }

    /// `J ← J Gᵀ` on columns `(k, k + 1)`.
    fn rotate_j(&mut self, k: usize, c: T, s: T) {
        for row in 0..N {
            let (a, b) = (self.j[(row, k)], self.j[(row, k + 1)]);
            self.j[(row, k)] = c * a + s * b;
            self.j[(row, k + 1)] = c * b - s * a;
        }
    }
}
