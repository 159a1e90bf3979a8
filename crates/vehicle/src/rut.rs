//! Rut maps (V-8): what a wheel leaves behind for the wheel of the next axle on the same side
//! (for two axles: the front wheel for the rear wheel).
//!
//! A ring buffer of `(X, s, d)` samples ordered by the along-slope coordinate `X` of the
//! centre of the wheel that leaves the rut. Memory is bounded: the capacity is fixed at
//! construction and only the window behind that wheel that the next one can still reach must
//! be kept. Pushing never
//! allocates; samples closer than the minimum spacing overwrite the newest one, so a slow or
//! stopped vehicle does not flood the buffer.

use terrain::PassHistory;

/// One rut sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RutSample {
    /// Along-slope coordinate of the centre of the wheel that leaves the rut `X_w` \[m\].
    pub x_m: f64,
    /// That wheel's slip when it was there `s` [-] (unclamped; raised to the slip its own
    /// soil had seen when it rolls in a rut itself).
    pub slip: f64,
    /// Rut depth below the virgin surface \[m\] (`d = z0_front` for two axles).
    pub depth_m: f64,
}

/// A bounded, position-indexed rut map for one side of one axle of the vehicle (V-8).
#[derive(Debug, Clone, PartialEq)]
pub struct RutMap {
    buf: Vec<RutSample>,
    /// Index of the oldest sample.
    head: usize,
    len: usize,
    min_spacing_m: f64,
}

impl RutMap {
    /// An empty map holding at most `capacity` samples (≥ 2) at least `min_spacing_m` \[m\]
    /// apart. Choose `capacity · min_spacing_m` longer than the wheelbase plus a margin.
    pub fn new(capacity: usize, min_spacing_m: f64) -> Self {
        let capacity = capacity.max(2);
        Self {
            buf: vec![
                RutSample {
                    x_m: 0.0,
                    slip: 0.0,
                    depth_m: 0.0,
                };
                capacity
            ],
            head: 0,
            len: 0,
            min_spacing_m: min_spacing_m.max(0.0),
        }
    }

    /// Number of stored samples.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the map is empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Capacity (maximum number of samples).
    pub fn capacity(&self) -> usize {
        self.buf.len()
    }

    fn at(&self, k: usize) -> RutSample {
        // `(head + k) % capacity` for `k < capacity` without a division: this sits in the
        // binary search of every rear-wheel lookup.
        let i = self.head + k;
        let cap = self.buf.len();
        self.buf[if i >= cap { i - cap } else { i }]
    }

    /// The oldest and newest sample positions `(X_min, X_max)` \[m\], if any.
    pub fn range_m(&self) -> Option<(f64, f64)> {
        (self.len > 0).then(|| (self.at(0).x_m, self.at(self.len - 1).x_m))
    }

    /// Appends a sample. A sample not at least the minimum spacing ahead of the newest one
    /// replaces the newest one's slip and depth (positions stay increasing). When full, the
    /// oldest sample is dropped. Never allocates.
    pub fn push(&mut self, s: RutSample) {
        if self.len > 0 {
            let last_k = (self.head + self.len - 1) % self.buf.len();
            let last = self.buf[last_k];
            if s.x_m < last.x_m + self.min_spacing_m {
                self.buf[last_k].slip = s.slip;
                self.buf[last_k].depth_m = s.depth_m;
                return;
            }
        }
        if self.len == self.buf.len() {
            self.head = (self.head + 1) % self.buf.len();
            self.len -= 1;
        }
        let k = (self.head + self.len) % self.buf.len();
        self.buf[k] = s;
        self.len += 1;
    }

    /// Slip and depth `(s, d)` at position `x_m` \[m\] by linear interpolation; clamped to the
    /// oldest / newest sample outside the stored range; `None` when empty.
    pub fn lookup(&self, x_m: f64) -> Option<(f64, f64)> {
        if self.len == 0 {
            return None;
        }
        let first = self.at(0);
        let last = self.at(self.len - 1);
        if x_m <= first.x_m {
            return Some((first.slip, first.depth_m));
        }
        if x_m >= last.x_m {
            return Some((last.slip, last.depth_m));
        }
        // Binary search for the last sample with x ≤ x_m (positions are increasing).
        let (mut lo, mut hi) = (0usize, self.len - 1);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if self.at(mid).x_m <= x_m {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let (a, b) = (self.at(lo), self.at(hi));
        let t = (x_m - a.x_m) / (b.x_m - a.x_m);
        Some((
            a.slip + t * (b.slip - a.slip),
            a.depth_m + t * (b.depth_m - a.depth_m),
        ))
    }

    /// The soil history and surface depth a wheel finds at `x_m` \[m\] behind the wheel
    /// that left this rut, its soil having seen `n_passes` passes: `s0 = max(0, s)` of the
    /// rut, capped at 1 (the range of Holm's fit), and the rut's depth (V-8); `s0 = 0` and depth
    /// 0 when the map is empty.
    pub fn behind(&self, x_m: f64, n_passes: u32) -> (PassHistory, f64) {
        let (s_prev, d) = self.lookup(x_m).unwrap_or((0.0, 0.0));
        (PassHistory::new(n_passes, s_prev.clamp(0.0, 1.0)), d)
    }
}
