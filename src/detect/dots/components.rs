//! Connected-component labelling (8-connected, two passes with union-find),
//! O(pixels), with per-component moments gathered on the second pass.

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

fn find(parent: &mut [u32], mut a: u32) -> u32 {
    while parent[a as usize] != a {
        let p = parent[parent[a as usize] as usize];
        parent[a as usize] = p;
        a = p;
    }
    a
}

fn union(parent: &mut [u32], a: u32, b: u32) -> u32 {
    let (ra, rb) = (find(parent, a), find(parent, b));
    let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
    parent[hi as usize] = lo;
    lo
}

/// Labels the `true` pixels of a row-major `w x h` mask. Returns the label
/// image (0 = background, components numbered from 1 in raster order of their
/// first pixel) and the components (`comps[k].label == k + 1`).
pub(crate) fn label(mask: &[bool], w: usize, h: usize) -> (Vec<u32>, Vec<Component>) {
    let mut labels = vec![0u32; w * h];
    if mask.len() != w * h || w == 0 || h == 0 {
        return (labels, Vec::new());
    }
    let mut parent: Vec<u32> = vec![0];
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            if !mask[i] {
                continue;
            }
            // decision tree: neighbours already connected among themselves
            // need no union (N joins W, NW, NE; W joins NW)
            let wl = if x > 0 { labels[i - 1] } else { 0 };
            let (nw, n, ne) = if y > 0 {
                let up = i - w;
                (
                    if x > 0 { labels[up - 1] } else { 0 },
                    labels[up],
                    if x + 1 < w { labels[up + 1] } else { 0 },
                )
            } else {
                (0, 0, 0)
            };
            let l = if n != 0 {
                n
            } else if ne != 0 {
                let other = if wl != 0 { wl } else { nw };
                if other != 0 {
                    union(&mut parent, ne, other)
                } else {
                    ne
                }
            } else if nw != 0 {
                nw
            } else if wl != 0 {
                wl
            } else {
                let fresh = parent.len() as u32;
                parent.push(fresh);
                fresh
            };
            labels[i] = l;
        }
    }
    // parent[l] <= l always, so one forward pass flattens every tree
    for l in 0..parent.len() {
        let p = parent[l] as usize;
        parent[l] = parent[p];
    }
    let mut compact = vec![0u32; parent.len()];
    let mut comps: Vec<Component> = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let i = y * w + x;
            let l = labels[i];
            if l == 0 {
                continue;
            }
            let root = parent[l as usize] as usize;
            if compact[root] == 0 {
                comps.push(Component::new(comps.len() as u32 + 1, x, y));
                compact[root] = comps.len() as u32;
            }
            let c = compact[root];
            labels[i] = c;
            comps[(c - 1) as usize].add(x, y);
        }
    }
    (labels, comps)
}
