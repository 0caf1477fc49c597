//! Cells merged into few rectangles: greedy maximal rectangles over a mask, each grown
//! along its row as far as the mask goes and then up as long as the whole span is set.
//! Every set cell is in exactly one rectangle; no unset cell is in any.

/// The rectangles `(column, row, width, height)` in cells covering exactly the set cells
/// of `mask` (`width × height`, row-major).
///
/// ```
/// use sim_core::scenario::import::merge_rectangles;
/// // an L of 3 cells: two rectangles
/// let mask = [true, false, true, true];
/// assert_eq!(merge_rectangles(&mask, 2, 2), vec![(0, 0, 1, 2), (1, 1, 1, 1)]);
/// ```
pub fn merge_rectangles(
    mask: &[bool],
    width: usize,
    height: usize,
) -> Vec<(usize, usize, usize, usize)> {
    let mut used = vec![false; width * height];
    let mut out = Vec::new();
    for j in 0..height {
        let mut i = 0;
        while i < width {
            let k = j * width + i;
            if !mask[k] || used[k] {
                i += 1;
                continue;
            }
            let mut w = 1;
            while i + w < width && mask[k + w] && !used[k + w] {
                w += 1;
            }
            let mut h = 1;
            'grow: while j + h < height {
                let row = (j + h) * width + i;
                for c in row..row + w {
                    if !mask[c] || used[c] {
                        break 'grow;
                    }
                }
                h += 1;
            }
            for r in j..j + h {
                used[r * width + i..r * width + i + w].fill(true);
            }
            out.push((i, j, w, h));
            i += w;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn rectangles_cover_exactly_the_set_cells(w in 1usize..12, h in 1usize..12, bits in proptest::collection::vec(any::<bool>(), 144)) {
            let mask = &bits[..w * h];
            let mut count = vec![0u8; w * h];
            for (i, j, rw, rh) in merge_rectangles(mask, w, h) {
                for r in j..j + rh {
                    for c in i..i + rw {
                        count[r * w + c] += 1;
                    }
                }
            }
            for k in 0..w * h {
                prop_assert_eq!(count[k], u8::from(mask[k]));
            }
        }
    }

    #[test]
    fn a_room_is_four_walls() {
        let (w, h) = (10, 8);
        let mask: Vec<bool> = (0..w * h)
            .map(|k| {
                let (i, j) = (k % w, k / w);
                i == 0 || j == 0 || i == w - 1 || j == h - 1
            })
            .collect();
        assert_eq!(merge_rectangles(&mask, w, h).len(), 4);
    }
}
