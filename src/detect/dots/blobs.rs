//! Dark blobs of a grid picture: 8-connected components of the dark mask
//! (labelled by `imageproc::region_labelling::connected_components`) and the
//! pixel moments of each, from which the binary centroid, the bounding box
//! and the roundness filter of step 3 of [`super::detect_grid`] come.
//!
//! No thesis equation: the study picked dots by eye. What a "round" blob is,
//! and which blobs count as dots, is left to the caller (the filters in
//! `mod.rs`).

use image::{GrayImage, ImageBuffer, Luma};
use imageproc::region_labelling::{connected_components, Connectivity};

/// Grey level of a dark (foreground) mask pixel; everything else is 255.
pub(crate) const DARK: u8 = 0;
/// Grey level of a background mask pixel.
const LIGHT: u8 = 255;

/// A label image: 0 = background, components numbered from 1 in raster order
/// of their first pixel.
pub(crate) type Labels = ImageBuffer<Luma<u32>, Vec<u32>>;

/// One 8-connected set of dark pixels and its pixel moments.
#[derive(Debug, Clone)]
pub(crate) struct Component {
    /// Label in the label image (1-based; 0 is background).
    pub label: u32,
    /// Number of pixels.
    pub area: u32,
    /// Inclusive bounding box `x0, y0, x1, y1`.
    pub bbox: [usize; 4],
    /// Sums of x, y, x^2, y^2, xy over pixel centres.
    sx: f64,
    sy: f64,
    sxx: f64,
    syy: f64,
    sxy: f64,
}

impl Component {
    fn new(label: u32, x: usize, y: usize) -> Self {
        Self {
            label,
            area: 0,
            bbox: [x, y, x, y],
            sx: 0.0,
            sy: 0.0,
            sxx: 0.0,
            syy: 0.0,
            sxy: 0.0,
        }
    }

    fn add(&mut self, x: usize, y: usize) {
        self.area += 1;
        self.bbox[0] = self.bbox[0].min(x);
        self.bbox[1] = self.bbox[1].min(y);
        self.bbox[2] = self.bbox[2].max(x);
        self.bbox[3] = self.bbox[3].max(y);
        let (fx, fy) = (x as f64 + 0.5, y as f64 + 0.5);
        self.sx += fx;
        self.sy += fy;
        self.sxx += fx * fx;
        self.syy += fy * fy;
        self.sxy += fx * fy;
    }

    /// True when the component has a pixel on the outermost image row/column.
    pub(crate) fn touches_border(&self, w: usize, h: usize) -> bool {
        self.bbox[0] == 0 || self.bbox[1] == 0 || self.bbox[2] + 1 >= w || self.bbox[3] + 1 >= h
    }

    /// Binary centroid (pixel centres at half-integers).
    pub(crate) fn centroid(&self) -> (f64, f64) {
        let n = f64::from(self.area.max(1));
        (self.sx / n, self.sy / n)
    }

    /// Roundness in `[0, 1]`: the smaller of the axis ratio of the moment
    /// ellipse (`sqrt(l2/l1)`) and the fill score `min(f, 1/f)`, where `f` is the
    /// area over the area of the moment ellipse (`4 pi sqrt(l1 l2)`). A filled
    /// disc scores ~1, an elongated or ragged blob scores low.
    pub(crate) fn roundness(&self) -> f64 {
        let n = f64::from(self.area.max(1));
        let (mx, my) = self.centroid();
        // + 1/12 per axis: the variance of a uniformly covered pixel
        let cxx = self.sxx / n - mx * mx + 1.0 / 12.0;
        let cyy = self.syy / n - my * my + 1.0 / 12.0;
        let cxy = self.sxy / n - mx * my;
        let tr = cxx + cyy;
        let disc = ((cxx - cyy) * (cxx - cyy) + 4.0 * cxy * cxy).sqrt();
        let l1 = 0.5 * (tr + disc);
        let l2 = 0.5 * (tr - disc);
        if l1 <= 0.0 || l2 <= 0.0 {
            return 0.0;
        }
        let axis_ratio = (l2 / l1).sqrt();
        let fill = n / (4.0 * std::f64::consts::PI * (l1 * l2).sqrt());
        let fill_score = if fill > 0.0 {
            fill.min(1.0 / fill)
        } else {
            0.0
        };
        axis_ratio.min(fill_score)
    }
}

/// Labels the dark (`DARK`) pixels of `mask`, 8-connected. Returns the label
/// image and the components (`comps[k].label == k + 1`). The mask must hold
/// fewer than 2^32 pixels (checked by the caller).
pub(crate) fn label(mask: &GrayImage) -> (Labels, Vec<Component>) {
    let labels = connected_components(mask, Connectivity::Eight, Luma([LIGHT]));
    let comps = measure(&labels);
    (labels, comps)
}

/// Moments of every component of a label image, in label order.
fn measure(labels: &Labels) -> Vec<Component> {
    let w = labels.width() as usize;
    let mut comps: Vec<Component> = Vec::new();
    for (i, &l) in labels.as_raw().iter().enumerate() {
        if l == 0 {
            continue;
        }
        let (x, y) = (i % w, i / w);
        // labels come in raster order of first pixel: a new one is the next
        if l as usize > comps.len() {
            comps.push(Component::new(l, x, y));
        }
        comps[(l - 1) as usize].add(x, y);
    }
    comps
}
