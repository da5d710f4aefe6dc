//! The enhanced NPL of Section 3.2: the Kinky Inference predictor (eqs. 48-50) over a sliding
//! window of the latest N samples (learning rule, eq. 51), the LACKI Lipschitz estimate ([24]),
//! and the comparative NPL of [18] (distance-based data selection) behind the same trait.

use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// One sample (s(r), f~(s(r))) of the data set D_n (eq. 47).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub s: Vec<f64>,
    pub f: Vec<f64>,
}

/// Infinity norm of a - b.
pub fn dist_inf(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// Eq. 47: the measured nonlinear dynamics f~ = X(r) - A X(r-1) - B U(r-1).
pub fn measured_f(x_now: &[f64], ax_prev: &[f64], bu_prev: &[f64]) -> Vec<f64> {
    x_now.iter().zip(ax_prev).zip(bu_prev).map(|((x, a), b)| x - a - b).collect()
}

/// Eq. 49 (upper) and eq. 50 (lower) bound functions of output j; eq. 48 is their midpoint.
pub fn ki_bounds(samples: &[&Sample], s: &[f64], j: usize, l: f64, e_bar: f64) -> (f64, f64) {
    ki_bounds_iter(samples.iter().copied(), s, j, l, e_bar)
}

/// `ki_bounds` over any sequence of samples (the window's own iterator: no list is built).
fn ki_bounds_iter<'a>(
    samples: impl Iterator<Item = &'a Sample>,
    s: &[f64],
    j: usize,
    l: f64,
    e_bar: f64,
) -> (f64, f64) {
    let mut up = f64::INFINITY;
    let mut lo = f64::NEG_INFINITY;
    for smp in samples {
        let d = l * dist_inf(s, &smp.s);
        up = up.min(smp.f[j] + d + e_bar);
        lo = lo.max(smp.f[j] - d - e_bar);
    }
    (up, lo)
}

/// Eq. 48: f_hat_j = (upper_j + lower_j)/2 for every output j; zero with no samples.
pub fn ki_predict(samples: &[&Sample], s: &[f64], l: f64, e_bar: f64, out: &mut [f64]) {
    ki_predict_iter(samples.iter().copied(), s, l, e_bar, out);
}

/// `ki_predict` over any (cloneable) sequence of samples, without allocation.
fn ki_predict_iter<'a, I: Iterator<Item = &'a Sample> + Clone>(
    samples: I,
    s: &[f64],
    l: f64,
    e_bar: f64,
    out: &mut [f64],
) {
    let empty = samples.clone().next().is_none();
    if empty {
        out.iter_mut().for_each(|o| *o = 0.0);
        return;
    }
    // every output's bounds in one pass over the samples, each sample's distance L |s - s_r| once
    // (the same minima and maxima, in the same sample order, as `ki_bounds` per output)
    const MAX: usize = 16;
    if out.len() > MAX {
        for (j, o) in out.iter_mut().enumerate() {
            let (u, lw) = ki_bounds_iter(samples.clone(), s, j, l, e_bar);
            *o = 0.5 * (u + lw);
        }
        return;
    }
    let nf = out.len();
    let (mut up, mut lo) = ([f64::INFINITY; MAX], [f64::NEG_INFINITY; MAX]);
    for smp in samples {
        let d = l * dist_inf(s, &smp.s);
        for j in 0..nf {
            up[j] = up[j].min(smp.f[j] + d + e_bar);
            lo[j] = lo[j].max(smp.f[j] - d - e_bar);
        }
    }
    for (j, o) in out.iter_mut().enumerate() {
        *o = 0.5 * (up[j] + lo[j]);
    }
}

/// LACKI ([24]): L = max over pairs of (||f~_i - f~_j||_inf - lambda) / ||s_i - s_j||_inf, at least 0
/// (0 with fewer than two samples; pairs at zero distance are skipped).
pub fn lacki_lipschitz(samples: &[Sample], lambda: f64) -> f64 {
    let mut l: f64 = 0.0;
    for i in 0..samples.len() {
        for j in (i + 1)..samples.len() {
            let ds = dist_inf(&samples[i].s, &samples[j].s);
            if ds > 0.0 {
                l = l.max((dist_inf(&samples[i].f, &samples[j].f) - lambda) / ds);
            }
        }
    }
    l
}

/// Online LACKI: the estimate never decreases as samples arrive.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct LackiOnline {
    pub samples: Vec<Sample>,
    pub lambda: f64,
    pub l: f64,
}

impl LackiOnline {
    pub fn new(lambda: f64) -> Self {
        Self { samples: Vec::new(), lambda, l: 0.0 }
    }
    pub fn push(&mut self, smp: Sample) -> f64 {
        for o in &self.samples {
            let ds = dist_inf(&o.s, &smp.s);
            if ds > 0.0 {
                self.l = self.l.max((dist_inf(&o.f, &smp.f) - self.lambda) / ds);
            }
        }
        self.samples.push(smp);
        self.l
    }
}

/// What a learner's KI predictor reads: its stored samples and the constants L, e_bar (eqs. 49, 50).
pub struct KiData<'a> {
    pub samples: &'a VecDeque<Sample>,
    pub l: f64,
    pub e_bar: f64,
}

/// A nonparametric learner of f (eq. 30/32): record samples (each learner its rule), predict
/// f_hat by KI over the stored ones.
pub trait Npl {
    /// Add the sample (s(r), f~(s(r))).
    fn record(&mut self, smp: Sample);
    /// The samples and constants the predictor uses.
    fn ki_data(&self) -> KiData<'_>;
    /// f_hat at s (eq. 48).
    fn predict(&self, s: &[f64], out: &mut [f64]) {
        let d = self.ki_data();
        ki_predict_iter(d.samples.iter(), s, d.l, d.e_bar, out);
    }
    /// Number of samples used by the predictor.
    fn len(&self) -> usize {
        self.ki_data().samples.len()
    }
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Append a sample and drop the oldest ones beyond `cap`.
fn push_capped(samples: &mut VecDeque<Sample>, smp: Sample, cap: usize) {
    samples.push_back(smp);
    while samples.len() > cap {
        samples.pop_front();
    }
}

/// The paper's enhanced NPL: KI over the latest N samples (eq. 51).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KiWindow {
    pub cap: usize,
    pub l: f64,
    pub e_bar: f64,
    pub window: VecDeque<Sample>,
}

impl KiWindow {
    pub fn new(cap: usize, l: f64, e_bar: f64) -> Self {
        Self { cap: cap.max(1), l, e_bar, window: VecDeque::with_capacity(cap.max(1) + 1) }
    }
}

impl Npl for KiWindow {
    /// Learning rule eq. 51: keep the latest N samples.
    fn record(&mut self, smp: Sample) {
        push_capped(&mut self.window, smp, self.cap);
    }
    fn ki_data(&self) -> KiData<'_> {
        KiData { samples: &self.window, l: self.l, e_bar: self.e_bar }
    }
}

/// The comparative NPL of [18]: a new sample is stored when it lies farther than eps (inf-norm)
/// from every stored sample, otherwise it replaces its nearest stored sample; at most cap samples
/// (the oldest stored one is dropped).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct DistanceNpl {
    pub cap: usize,
    pub eps: f64,
    pub l: f64,
    pub e_bar: f64,
    pub data: VecDeque<Sample>,
}

impl DistanceNpl {
    pub fn new(cap: usize, eps: f64, l: f64, e_bar: f64) -> Self {
        Self { cap: cap.max(1), eps, l, e_bar, data: VecDeque::new() }
    }
}

impl Npl for DistanceNpl {
    fn record(&mut self, smp: Sample) {
        let nearest =
            self.data.iter().enumerate().map(|(i, o)| (i, dist_inf(&o.s, &smp.s))).min_by(|a, b| a.1.total_cmp(&b.1));
        match nearest {
            Some((i, d)) if d <= self.eps => self.data[i] = smp,
            _ => push_capped(&mut self.data, smp, self.cap),
        }
    }
    fn ki_data(&self) -> KiData<'_> {
        KiData { samples: &self.data, l: self.l, e_bar: self.e_bar }
    }
}

/// The learner chosen by `ki.method` (serializable as a whole).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Learner {
    Window(KiWindow),
    Distance(DistanceNpl),
}

impl Npl for Learner {
    fn record(&mut self, smp: Sample) {
        match self {
            Learner::Window(w) => w.record(smp),
            Learner::Distance(d) => d.record(smp),
        }
    }
    fn ki_data(&self) -> KiData<'_> {
        match self {
            Learner::Window(w) => w.ki_data(),
            Learner::Distance(d) => d.ki_data(),
        }
    }
}

/// Parse a CSV of samples: each line `s_1,...,s_ns,f_1,...,f_nf` (header lines and '#' comments
/// skipped when not numeric). Returns an error naming the line on a malformed row.
pub fn parse_samples_csv(text: &str, ns: usize) -> Result<Vec<Sample>, String> {
    let mut out = Vec::new();
    let mut width = None;
    for (ln, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let vals: Result<Vec<f64>, _> = line.split(',').map(|c| c.trim().parse::<f64>()).collect();
        let vals = match vals {
            Ok(v) => v,
            Err(_) if out.is_empty() && width.is_none() => continue, // header
            Err(e) => return Err(format!("line {}: {e}", ln + 1)),
        };
        if vals.len() <= ns {
            return Err(format!("line {}: {} columns, need more than ns = {ns}", ln + 1, vals.len()));
        }
        if *width.get_or_insert(vals.len()) != vals.len() {
            return Err(format!("line {}: column count changed", ln + 1));
        }
        if vals.iter().any(|v| !v.is_finite()) {
            return Err(format!("line {}: non-finite value", ln + 1));
        }
        out.push(Sample { s: vals[..ns].to_vec(), f: vals[ns..].to_vec() });
    }
    Ok(out)
}
