//! Sub-pixel dot centre: intensity-weighted centroid over the component's
//! dilated bounding box, weights `max(bg(x, y) - I, 0)`, where the background
//! `bg` is a plane fitted to a ring of pixels around that box. The plane (not a
//! constant) keeps an illumination gradient from pulling the centre toward
//! the darker side (the plane is a 3x3 least-squares solve, nalgebra's LU);
//! using grey levels (not the binary mask) lets the partly
//! covered, anti-aliased edge pixels count by how much of them is dark.

use image::GrayImage;
use nalgebra::{Matrix3, SMatrix, Vector3};

use super::blobs::{Component, Labels, DARK};

/// Margin added around the component's bounding box for the weighted sum, px.
pub(crate) const CENTROID_MARGIN_PX: usize = 2;
/// Width of the background ring outside that region, px.
pub(crate) const RING_WIDTH_PX: usize = 2;
/// Fewest ring pixels for a plane fit (below it a constant is used).
const MIN_RING_PIXELS_FOR_PLANE: usize = 12;

/// Result of the weighted centroid.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Centre {
    pub u: f64,
    pub v: f64,
}

/// Smallest `|det|` of a 3x3 normal-equation matrix taken as solvable.
pub(crate) const MIN_DETERMINANT: f64 = 1e-9;

/// Solves `a x = b` for a 3x3 system by LU decomposition (one or more
/// right-hand sides as the columns of `b`); `None` when `|det a|` is below
/// [`MIN_DETERMINANT`] or not finite.
pub(crate) fn solve3<const C: usize>(
    a: &Matrix3<f64>,
    b: &SMatrix<f64, 3, C>,
) -> Option<SMatrix<f64, 3, C>> {
    let lu = a.lu();
    let d = lu.determinant();
    if !d.is_finite() || d.abs() < MIN_DETERMINANT {
        return None;
    }
    lu.solve(b)
}

/// Weighted centre of `comp`. `labels`/`mask` are the label image and dark
/// mask; pixels of other components are excluded from both the weights and
/// the background ring, dark pixels from the ring.
pub(crate) fn weighted_centre(
    img: &GrayImage,
    labels: &Labels,
    mask: &GrayImage,
    comp: &Component,
) -> Option<Centre> {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let raw = img.as_raw();
    let (labels, mask) = (labels.as_raw(), mask.as_raw());
    let [bx0, by0, bx1, by1] = comp.bbox;
    let x0 = bx0.saturating_sub(CENTROID_MARGIN_PX);
    let y0 = by0.saturating_sub(CENTROID_MARGIN_PX);
    let x1 = (bx1 + CENTROID_MARGIN_PX).min(w - 1);
    let y1 = (by1 + CENTROID_MARGIN_PX).min(h - 1);
    let (cx, cy) = comp.centroid();

    // background plane bg = a + b (x - cx) + c (y - cy) from the ring
    let rx0 = x0.saturating_sub(RING_WIDTH_PX);
    let ry0 = y0.saturating_sub(RING_WIDTH_PX);
    let rx1 = (x1 + RING_WIDTH_PX).min(w - 1);
    let ry1 = (y1 + RING_WIDTH_PX).min(h - 1);
    let mut ata = Matrix3::<f64>::zeros();
    let mut atb = Vector3::<f64>::zeros();
    let mut n = 0usize;
    for y in ry0..=ry1 {
        let inner_row = y >= y0 && y <= y1;
        for x in rx0..=rx1 {
            if inner_row && x >= x0 && x <= x1 {
                continue;
            }
            let i = y * w + x;
            if mask[i] == DARK || labels[i] != 0 {
                continue;
            }
            let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
            let row = Vector3::new(1.0, dx, dy);
            ata += row * row.transpose();
            atb += row * f64::from(raw[i]);
            n += 1;
        }
    }
    if n == 0 {
        return None;
    }
    let plane = if n >= MIN_RING_PIXELS_FOR_PLANE {
        solve3(&ata, &atb)
    } else {
        None
    };
    let plane = plane.unwrap_or(Vector3::new(atb[0] / ata[(0, 0)], 0.0, 0.0));

    let (mut sw, mut swx, mut swy) = (0.0f64, 0.0f64, 0.0f64);
    for y in y0..=y1 {
        let fy = y as f64 + 0.5;
        for x in x0..=x1 {
            let i = y * w + x;
            let l = labels[i];
            if l != 0 && l != comp.label {
                continue;
            }
            let fx = x as f64 + 0.5;
            let bg = plane[0] + plane[1] * (fx - cx) + plane[2] * (fy - cy);
            let wgt = (bg - f64::from(raw[i])).max(0.0);
            sw += wgt;
            swx += wgt * fx;
            swy += wgt * fy;
        }
    }
    if sw <= 0.0 || !sw.is_finite() {
        return None;
    }
    Some(Centre {
        u: swx / sw,
        v: swy / sw,
    })
}
