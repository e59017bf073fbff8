//! Uniform sample times from a start to an end time: `t0, t0 + dt, t0 + 2·dt, …`, always ending
//! exactly at the end time.

/// The times `t0 + j·dt` up to `t_end`, then `t_end` itself when it is not on the grid.
///
/// A grid time within `1e-9·dt` of `t_end` is taken as `t_end`. Times are computed by
/// multiplication, so they do not drift over long runs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SampleGrid {
    t0: f64,
    dt: f64,
    t_end: f64,
    len: usize,
}

impl SampleGrid {
    /// The grid; needs `dt > 0` and `t_end >= t0`, all finite.
    pub(crate) fn new(t0: f64, dt: f64, t_end: f64) -> Self {
        let intervals = (t_end - t0) / dt;
        let whole = (intervals + 1e-9).floor();
        let on_grid = intervals - whole <= 1e-9;
        // `whole` uniform steps after t0, plus t_end when it is not the last of them.
        let len = whole as usize + if on_grid { 1 } else { 2 };
        Self { t0, dt, t_end, len }
    }

    /// How many samples a grid would hold, without building it (may be huge or infinite).
    pub(crate) fn count(t0: f64, dt: f64, t_end: f64) -> f64 {
        ((t_end - t0) / dt + 1e-9).floor() + 2.0
    }

    /// Number of sample times.
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// Sample time `j` (`j < len`).
    pub(crate) fn time(&self, j: usize) -> f64 {
        if j + 1 >= self.len {
            self.t_end
        } else {
            self.t0 + j as f64 * self.dt
        }
    }
}

#[cfg(test)]
mod tests {
    use super::SampleGrid;

    fn times(t0: f64, dt: f64, t_end: f64) -> Vec<f64> {
        let g = SampleGrid::new(t0, dt, t_end);
        (0..g.len()).map(|j| g.time(j)).collect()
    }

    #[test]
    fn grid_that_divides_the_span_ends_on_t_end() {
        assert_eq!(times(0.0, 0.25, 1.0), vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        // 0.1 does not divide 0.3 exactly in binary; the last time is still t_end.
        assert_eq!(times(0.0, 0.1, 0.3), vec![0.0, 0.1, 0.2, 0.3]);
    }

    #[test]
    fn grid_that_does_not_divide_the_span_appends_t_end() {
        let t = times(1.0, 0.4, 2.0);
        assert_eq!(t.len(), 4);
        for (got, want) in t.iter().zip([1.0, 1.4, 1.8, 2.0]) {
            assert!((got - want).abs() < 1e-15, "{got} != {want}");
        }
        assert_eq!(t[3], 2.0);
    }

    #[test]
    fn empty_span_is_one_sample() {
        assert_eq!(times(3.0, 0.5, 3.0), vec![3.0]);
    }
}
