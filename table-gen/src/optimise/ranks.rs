//! The first-sample keys of a progressive screen tile: which of its 2^R
//! samples each pixel takes first, optimised so that every power-of-two
//! prefix of a pixel's samples keeps the error image blue (issue 27,
//! progressive).
//!
//! Pixel p of local index v owns the 2^R consecutive Sobol' indices
//! v·2^R + t. Its sample j reads index v·2^R + (ω(j) ⊕ ω(0) ⊕ r_p), ω a
//! nested scramble of j's R digits, so its first 2^q samples are the
//! aligned block of 2^q indices holding r_p: a (0, q, 2)-net whatever
//! r_p, and r_p picks which block (and the first sample's cell).
//!
//! This optimiser picks r_p per pixel to minimise Σ_q ‖G ∗ E_q‖² over the
//! prefixes 2^q < 2^R (the full count does not depend on r), each prefix
//! weighing 1 at the start, by coordinate descent: a pixel takes its best
//! key, priced from the kept C = A ∗ E as in [`super::zorder`].
//!
//! The same descent picks the 1-spp digital shifts ([`Kind::Shifts`]): a
//! pixel's one sample (index v) with the top b bits of x and y flipped,
//! one of 4^b points per pixel, priced at the single prefix 1 (the freedom
//! Heitz et al. 2019's per-pixel scrambles have at 1 spp).

use super::zorder::{best_move, point, Torus};
use crate::analysis::screen::Edge;
use bluegrid::parts::splitmix64;
use rayon::prelude::*;

/// What a pixel's choice is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Its first-sample key among 2^R samples, priced at every prefix.
    Keys,
    /// The 1-spp sample's flips of the top b bits of x (low nibble) and y
    /// (high nibble), priced at 1 spp.
    Shifts(u32),
}

/// What the optimiser minimises over.
#[derive(Clone, Debug)]
pub struct FirstSetup {
    /// What a pixel chooses.
    pub kind: Kind,
    /// R: a pixel owns 2^R samples (keys).
    pub rank_bits: u32,
    /// The tile's order (local index of pixel y·side + x).
    pub order: Vec<u16>,
    /// Pixels a side.
    pub side: usize,
    /// The training edges.
    pub edges: Vec<Edge>,
    /// The scramble keys (x, y).
    pub keys: [u32; 2],
}

impl FirstSetup {
    /// The prefixes priced: 2^q for q < R (keys), or 1 (shifts).
    fn prefixes(&self) -> usize {
        match self.kind {
            Kind::Keys => self.rank_bits as usize,
            Kind::Shifts(_) => 1,
        }
    }

    /// Pixel p's 1-spp point flipped by shift byte `v`, in [0, 1)².
    pub fn shifted(&self, p: usize, v: u8) -> [f64; 2] {
        let b = match self.kind {
            Kind::Shifts(b) => b,
            Kind::Keys => 0,
        };
        let flip = |n: u8| ((u64::from(n & 15) << 32) >> b) as u32;
        let [x, y] = point(u32::from(self.order[p]), self.keys);
        [x ^ flip(v), y ^ flip(v >> 4)].map(|u| f64::from(u) / 4_294_967_296.0)
    }

    /// Sample t of pixel p, in [0, 1)².
    pub fn sample(&self, p: usize, t: u32) -> [f64; 2] {
        let v = u32::from(self.order[p]);
        point((v << self.rank_bits) | t, self.keys).map(|u| f64::from(u) / 4_294_967_296.0)
    }
}

/// The optimiser's state.
pub struct FirstState {
    setup: FirstSetup,
    torus: Torus,
    /// Columns per pixel: prefixes × edges.
    width: usize,
    truth: Vec<f64>,
    /// Each prefix's weight (1 / √ its start energy).
    weight: Vec<f64>,
    e: Vec<f64>,
    c: Vec<f64>,
    /// Each pixel's choice (row-major): its first-sample key, < 2^R, or
    /// its shift byte.
    pub ranks: Vec<u8>,
    /// Σ ⟨E, A ∗ E⟩ over prefixes and edges.
    pub energy: f64,
    /// Price ⟨δ, A δ⟩ (false only in the tests' control).
    self_term: bool,
}

/// `pixels` values below 2^bits drawn from a hash of `seed`: a start.
pub fn hashed(pixels: usize, bits: u32, seed: u64) -> Vec<u8> {
    (0..pixels as u64).map(|p| (splitmix64(seed ^ splitmix64(p ^ 0x7f4a_7c15)) & ((1 << bits) - 1)) as u8).collect()
}

impl FirstState {
    /// The state of `ranks` under `setup`.
    pub fn new(setup: FirstSetup, ranks: Vec<u8>) -> FirstState {
        let n = setup.side * setup.side;
        let width = setup.prefixes() * setup.edges.len();
        let truth = setup.edges.iter().map(Edge::truth).collect();
        let torus = Torus::new(setup.side);
        let mut st = FirstState {
            weight: vec![1.0; setup.prefixes()],
            setup,
            torus,
            width,
            truth,
            e: vec![0.0; n * width],
            c: vec![0.0; n * width],
            ranks,
            energy: 0.0,
            self_term: true,
        };
        st.rebuild();
        let k = st.setup.edges.len();
        let mut per = vec![0.0; st.setup.prefixes()];
        for (i, (e, c)) in st.e.iter().zip(&st.c).enumerate() {
            per[(i % width) / k] += e * c;
        }
        st.weight = per.iter().map(|p| 1.0 / p.max(f64::MIN_POSITIVE).sqrt()).collect();
        st.rebuild();
        st
    }

    /// Pixel p's running hit counts: entry t·edges + k counts its samples
    /// below t inside edge k.
    fn counts(&self, p: usize) -> Vec<u16> {
        let k = self.setup.edges.len();
        let rows = (1usize << self.setup.rank_bits) + 1;
        let mut out = vec![0u16; rows * k];
        for t in 0..rows - 1 {
            let q = self.setup.sample(p, t as u32);
            for (ki, e) in self.setup.edges.iter().enumerate() {
                out[(t + 1) * k + ki] = out[t * k + ki] + u16::from(e.at(q) > 0.5);
            }
        }
        out
    }

    /// The weighted errors under key `r` from a pixel's `counts`.
    fn errors(&self, counts: &[u16], r: usize, out: &mut [f64]) {
        let k = self.setup.edges.len();
        let at = |t: usize| &counts[t * k..][..k];
        for q in 0..self.setup.prefixes() {
            let b = r >> q;
            let (lo, hi) = (at(b << q), at((b + 1) << q));
            let (inv, w) = (1.0 / (1u32 << q) as f64, self.weight[q]);
            for (((o, l), h), tr) in out[q * k..(q + 1) * k].iter_mut().zip(lo).zip(hi).zip(&self.truth) {
                *o = (f64::from(h - l) * inv - tr) * w;
            }
        }
    }

    /// The weighted 1-spp errors of pixel `p` under shift byte `v`.
    fn shift_errors(&self, p: usize, v: u8, out: &mut [f64]) {
        let q = self.setup.shifted(p, v);
        let w = self.weight[0];
        for ((o, e), tr) in out.iter_mut().zip(&self.setup.edges).zip(&self.truth) {
            *o = (if e.at(q) > 0.5 { 1.0 } else { 0.0 } - tr) * w;
        }
    }

    /// Pixel p's errors under its current choice.
    fn current(&self, p: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.width];
        match self.setup.kind {
            Kind::Keys => self.errors(&self.counts(p), self.ranks[p] as usize, &mut out),
            Kind::Shifts(_) => self.shift_errors(p, self.ranks[p], &mut out),
        }
        out
    }

    /// Every choice of pixel `p`, with its errors, in increasing order.
    fn candidates(&self, p: usize) -> Vec<(u8, Vec<f64>)> {
        let width = self.width;
        match self.setup.kind {
            Kind::Keys => {
                let counts = self.counts(p);
                (0..1usize << self.setup.rank_bits)
                    .map(|r| {
                        let mut out = vec![0.0; width];
                        self.errors(&counts, r, &mut out);
                        (r as u8, out)
                    })
                    .collect()
            }
            Kind::Shifts(b) => (0..1usize << (2 * b))
                .into_par_iter()
                .map(|i| {
                    let v = ((i & ((1 << b) - 1)) | (i >> b) << 4) as u8;
                    let mut out = vec![0.0; width];
                    self.shift_errors(p, v, &mut out);
                    (v, out)
                })
                .collect(),
        }
    }

    /// The energy change of giving pixel `p` errors `new`.
    fn price(&self, p: usize, new: &[f64]) -> f64 {
        let width = self.width;
        let a0 = if self.self_term { self.torus.a_at(0, 0) } else { 0.0 };
        let (cur, c) = (&self.e[p * width..][..width], &self.c[p * width..][..width]);
        new.iter().zip(cur).zip(c).map(|((n, o), c)| (n - o) * (2.0 * c + a0 * (n - o))).sum()
    }

    /// Gives pixel `p` errors `new` at energy change `delta`, updating C.
    fn apply(&mut self, p: usize, new: &[f64], delta: f64) {
        let width = self.width;
        let d: Vec<f64> = new.iter().zip(&self.e[p * width..][..width]).map(|(n, o)| n - o).collect();
        self.e[p * width..][..width].copy_from_slice(new);
        self.torus.add_at_par(&mut self.c, width, p, &d);
        self.energy += delta;
    }

    /// E and C from the keys, and the energy, from scratch.
    pub fn rebuild(&mut self) {
        let n = self.setup.side * self.setup.side;
        let width = self.width;
        let rows: Vec<Vec<f64>> = (0..n).into_par_iter().map(|p| self.current(p)).collect();
        for (p, row) in rows.iter().enumerate() {
            self.e[p * width..(p + 1) * width].copy_from_slice(row);
        }
        self.c = self.torus.convolve(&self.e, width);
        self.energy = self.e.iter().zip(&self.c).map(|(a, b)| a * b).sum();
    }

    /// The best of `candidates` (errors of each), ties to the first.
    fn best(&self, p: usize, candidates: &[(u8, Vec<f64>)]) -> Option<(usize, f64)> {
        best_move(candidates.par_iter().enumerate().map(|(i, (_, new))| (self.price(p, new), i)), self.energy)
    }

    /// One sweep: every pixel, in a scattered order, takes its best choice
    /// (ties to the lower). Calls `tick` after each pixel; returns the
    /// pixels changed.
    pub fn sweep(&mut self, mut tick: impl FnMut()) -> usize {
        let n = self.setup.side * self.setup.side;
        let mut moves = 0;
        // An odd stride visits every pixel once, neighbours far apart.
        for i in 0..n {
            let p = (i * 2213) % n;
            let choices = self.candidates(p);
            if let Some((r, delta)) = self.best(p, &choices) {
                self.apply(p, &choices[r].1, delta);
                self.ranks[p] = choices[r].0;
                moves += 1;
            }
            tick();
        }
        moves
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimise::zorder::Tile;

    fn small() -> FirstSetup {
        FirstSetup {
            kind: Kind::Keys,
            rank_bits: 3,
            order: Tile::hashed(3, 2).order(),
            side: 8,
            edges: Edge::random(12, 5),
            keys: [0x1234_5678, 0x9abc_def1],
        }
    }

    /// The energy kept by increments equals the energy rebuilt from
    /// scratch, and it falls; the same sweep priced without the ⟨δ, A δ⟩
    /// term (the control) keeps an energy that drifts from the rebuilt.
    #[test]
    fn incremental_energy_is_the_rebuilt_energy() {
        let mut st = FirstState::new(small(), hashed(64, 3, 1));
        let start = st.energy;
        let moves = st.sweep(|| {}) + st.sweep(|| {});
        assert!(moves > 0);
        let kept = st.energy;
        st.rebuild();
        assert!((kept - st.energy).abs() < 1e-9 * st.energy, "kept {kept}, rebuilt {}", st.energy);
        assert!(st.energy < 0.8 * start, "little descent: {start} to {}", st.energy);
        let mut control = FirstState::new(small(), hashed(64, 3, 1));
        control.self_term = false;
        control.sweep(|| {});
        let kept = control.energy;
        control.rebuild();
        assert!((kept - control.energy).abs() > 1e-6 * control.energy, "the control kept {kept}");
    }

    /// Same setup and start, same keys, bit for bit.
    #[test]
    fn sweeps_are_deterministic() {
        let run = || {
            let mut st = FirstState::new(small(), hashed(64, 3, 4));
            st.sweep(|| {});
            st.ranks
        };
        assert_eq!(run(), run());
    }

    /// The shift descent keeps its energy too, and lowers it from the
    /// unshifted start; a shift byte moves the 1-spp point's top bits only.
    #[test]
    fn shift_descent_keeps_its_energy_and_flips_only_top_bits() {
        let setup = FirstSetup { kind: Kind::Shifts(2), ..small() };
        let [x0, y0] = setup.shifted(9, 0);
        let [x1, y1] = setup.shifted(9, 0x21);
        let fine = |a: f64, b: f64| (a * 4_294_967_296.0) as u32 ^ (b * 4_294_967_296.0) as u32;
        assert_eq!((fine(x0, x1), fine(y0, y1)), (1 << 30, 2 << 30));
        let mut st = FirstState::new(setup, vec![0; 64]);
        let start = st.energy;
        assert!(st.sweep(|| {}) > 0);
        let kept = st.energy;
        st.rebuild();
        assert!((kept - st.energy).abs() < 1e-9 * st.energy, "kept {kept}, rebuilt {}", st.energy);
        assert!(st.energy < 0.9 * start, "little descent: {start} to {}", st.energy);
        assert!(st.ranks.iter().all(|&v| v & 0xcc == 0), "a nibble above 2 bits");
    }
}
