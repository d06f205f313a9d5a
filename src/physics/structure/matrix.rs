//! The small dense matrix of the modal model (a few rows by a few columns, row-major).

use serde::Serialize;

/// A small dense row-major square matrix (modal matrices are a few by a few).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Matrix {
    /// Number of rows and columns.
    pub n: usize,
    /// Row-major entries, `n * n` of them.
    pub data: Vec<f64>,
}

impl Matrix {
    /// The n×n zero matrix.
    pub fn zeros(n: usize) -> Self {
        Self {
            n,
            data: vec![0.0; n * n],
        }
    }
    /// Entry (i, j).
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.data[i * self.n + j]
    }
    /// Mutable entry (i, j).
    #[inline]
    pub fn at(&mut self, i: usize, j: usize) -> &mut f64 {
        &mut self.data[i * self.n + j]
    }
    /// The transpose.
    pub fn transpose(&self) -> Self {
        let mut t = Self::zeros(self.n);
        for i in 0..self.n {
            for j in 0..self.n {
                *t.at(j, i) = self.get(i, j);
            }
        }
        t
    }
    /// `self + s * other`.
    pub fn add_scaled(&self, s: f64, other: &Matrix) -> Self {
        Self {
            n: self.n,
            data: self
                .data
                .iter()
                .zip(&other.data)
                .map(|(a, b)| a + s * b)
                .collect(),
        }
    }
    /// `s * self`.
    pub fn scaled(&self, s: f64) -> Self {
        Self {
            n: self.n,
            data: self.data.iter().map(|a| s * a).collect(),
        }
    }
    /// Matrix product.
    pub fn mul(&self, other: &Matrix) -> Self {
        let n = self.n;
        let mut r = Self::zeros(n);
        for i in 0..n {
            for k in 0..n {
                let a = self.get(i, k);
                for j in 0..n {
                    r.data[i * n + j] += a * other.get(k, j);
                }
            }
        }
        r
    }
}
