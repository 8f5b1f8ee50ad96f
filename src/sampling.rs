//! Host-side sampling tables.

use crate::gpu::layout::AliasEntry;

/// Walker–Vose alias table for weights `w` (any non-negative scale); returns the table and the
/// normalised pmf. All-zero weights give a uniform table.
pub fn alias_table(w: &[f64]) -> (Vec<AliasEntry>, Vec<f32>) {
    let n = w.len();
    if n == 0 {
        return (vec![], vec![]);
    }
    let total: f64 = w.iter().sum();
    let pmf: Vec<f64> = if total > 0.0 { w.iter().map(|x| x / total).collect() } else { vec![1.0 / n as f64; n] };
    let mut scaled: Vec<f64> = pmf.iter().map(|p| p * n as f64).collect();
    let mut table = vec![AliasEntry { q: 1.0, alias_index: 0 }; n];
    let (mut small, mut large): (Vec<usize>, Vec<usize>) = (0..n).partition(|&i| scaled[i] < 1.0);
    while let (Some(s), Some(&l)) = (small.pop(), large.last()) {
        table[s] = AliasEntry { q: scaled[s] as f32, alias_index: l as u32 };
        scaled[l] -= 1.0 - scaled[s];
        if scaled[l] < 1.0 {
            large.pop();
            small.push(l);
        }
    }
    for i in small.into_iter().chain(large) {
        table[i] = AliasEntry { q: 1.0, alias_index: i as u32 };
    }
    (table, pmf.iter().map(|&p| p as f32).collect())
}

/// The probability with which the table picks each entry (for tests).
pub fn alias_pmf(table: &[AliasEntry]) -> Vec<f64> {
    let n = table.len() as f64;
    let mut p = vec![0.0; table.len()];
    for (i, e) in table.iter().enumerate() {
        p[i] += e.q as f64 / n;
        p[e.alias_index as usize] += (1.0 - e.q as f64) / n;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn alias_table_reproduces_weights() {
        let w = [1.0, 0.0, 3.0, 6.0, 0.5];
        let (t, pmf) = alias_table(&w);
        let got = alias_pmf(&t);
        for i in 0..w.len() {
            assert!((got[i] - w[i] / 10.5).abs() < 1e-6, "entry {i}: {} vs {}", got[i], w[i] / 10.5);
            assert!((pmf[i] as f64 - w[i] / 10.5).abs() < 1e-6);
        }
    }
}
