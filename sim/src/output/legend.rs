//! Where a plot's legend goes: in a column of its own right of the plotting area, never over
//! the data. A corner of the plot "with the least data" still covers some whenever the curves
//! fill the panel (a disturbance ramp, eight gimbal angles), and moves from panel to panel;
//! outside on the right it hides nothing and lines up across panels. [`legend_layout`] sizes
//! that column: the entries top-down in as many columns as the panel's height needs.

/// A legend's columns and rows and its size (px, at scale 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LegendLayout {
    /// Entry columns.
    pub columns: usize,
    /// Entries per column.
    pub rows: usize,
    /// Width of one entry column: line sample, gap, the widest text, padding.
    pub column_width: u32,
    /// Width of the whole legend.
    pub width: u32,
    /// Height of the whole legend.
    pub height: u32,
}

/// Length of the line sample in front of an entry (px).
pub const SAMPLE: u32 = 24;
/// Gap between the sample and the text, and padding around the legend (px).
pub const GAP: u32 = 6;

/// Lays out entries whose texts are `text_widths` wide, in rows `row_height` high, within
/// `height`: one column while they fit, else as many as needed (at least one row each).
pub fn legend_layout(text_widths: &[u32], row_height: u32, height: u32) -> LegendLayout {
    let n = text_widths.len();
    let per_column = ((height.saturating_sub(2 * GAP)) / row_height.max(1)).max(1) as usize;
    let columns = n.div_ceil(per_column).max(1);
    let rows = n.div_ceil(columns);
    let widest = text_widths.iter().copied().max().unwrap_or(0);
    let column_width = SAMPLE + 2 * GAP + widest + GAP;
    LegendLayout {
        columns,
        rows,
        column_width,
        width: columns as u32 * column_width + GAP,
        height: rows as u32 * row_height + 2 * GAP,
    }
}

impl LegendLayout {
    /// The top-left corner of entry `i` (px), relative to the legend's top left: down the
    /// first column, then the next.
    pub fn entry(&self, i: usize, row_height: u32) -> (u32, u32) {
        let (c, r) = (i / self.rows.max(1), i % self.rows.max(1));
        (
            GAP + c as u32 * self.column_width,
            GAP + r as u32 * row_height,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::{GAP, SAMPLE, legend_layout};

    #[test]
    fn a_few_entries_take_one_column_as_wide_as_the_widest() {
        let l = legend_layout(&[30, 80, 50], 18, 250);
        assert_eq!((l.columns, l.rows), (1, 3));
        assert_eq!(l.column_width, SAMPLE + 3 * GAP + 80);
        assert_eq!(l.height, 3 * 18 + 2 * GAP);
        assert_eq!(l.entry(2, 18), (GAP, GAP + 36));
    }

    #[test]
    fn entries_that_do_not_fit_the_height_wrap_into_columns_that_do() {
        for (n, height) in [(16, 200), (8, 60), (40, 250), (3, 1)] {
            let widths = vec![40; n];
            let l = legend_layout(&widths, 18, height);
            assert!(l.columns * l.rows >= n, "{n} in {l:?}");
            if l.rows > 1 {
                assert!(l.height <= height, "{n} entries in {height} px: {l:?}");
            }
            // Every entry lies inside the legend.
            for i in 0..n {
                let (x, y) = l.entry(i, 18);
                assert!(
                    x + l.column_width <= l.width && y + 18 <= l.height,
                    "{i}: {l:?}"
                );
            }
        }
        assert_eq!(legend_layout(&[40; 16], 18, 200).columns, 2);
    }
}
