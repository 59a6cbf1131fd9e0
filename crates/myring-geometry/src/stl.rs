//! A closed, consistently outward-oriented triangulation of the hull surface, binary and ASCII
//! STL writers, the enclosed volume by the divergence theorem and a watertightness check.
//!
//! Stations: the nose tip and the tail end are single vertices closed by triangle fans; between
//! them lie rings of `n_circ` vertices at stations that include both joints. The nose stations
//! are uniform in `u` of `x = a u^n` (dense near the tip, where r ~ x^(1/n)), the body stations
//! uniform in x, the tail stations at `s = c sin(pi tau / 2)` (dense near the tail end). The
//! intervals are shared among the sections in proportion to the chord lengths of the nose and
//! the tail and a quarter of the body length (the straight body needs no resolution, only
//! moderate triangle aspect ratios). Normals point out of the body (right-hand rule).
use crate::{Myring, Section};
use std::collections::HashMap;
use std::f64::consts::PI;
use std::io::Write;
use thiserror::Error;

/// Default number of axial stations (tips included) for `glider hull --stl`.
pub const DEFAULT_N_AXIAL: usize = 200;
/// Default number of vertices around each ring.
pub const DEFAULT_N_CIRC: usize = 64;
/// The most triangles a mesh may have (about 1 GB of binary STL, 0.7 GB of mesh in memory).
pub const MAX_TRIANGLES: usize = 20_000_000;

/// Mesh and STL errors.
#[derive(Debug, Error)]
pub enum StlError {
    /// A resolution below its minimum.
    #[error("{parameter} = {value}: must be >= {minimum}")]
    Resolution {
        /// `n_axial`, `n_circ` or a section's interval count.
        parameter: &'static str,
        /// The value given.
        value: usize,
        /// The smallest allowed value.
        minimum: usize,
    },
    /// An edge is not shared by exactly two oppositely oriented triangles.
    #[error(
        "mesh is not watertight: edge {from} -> {to} is used {forward} time(s) in this direction and {backward} time(s) reversed (a closed, consistently oriented surface has 1 and 1)"
    )]
    NotWatertight {
        /// First vertex of the edge.
        from: usize,
        /// Second vertex.
        to: usize,
        /// Triangles with the directed edge from -> to.
        forward: usize,
        /// Triangles with to -> from.
        backward: usize,
    },
    /// A mesh with more triangles than [`MAX_TRIANGLES`], refused before anything is allocated.
    #[error(
        "n_axial = {n_axial} x n_circ = {n_circ} gives 2 n_circ (n_axial - 2) = {triangles} triangles, more than the limit of {limit}: use fewer axial or circumferential subdivisions"
    )]
    TooManyTriangles {
        /// Axial stations, the two tips included (for explicit sections, their interval
        /// counts summed, plus 1).
        n_axial: usize,
        /// Vertices around each ring.
        n_circ: usize,
        /// The triangles the mesh would have.
        triangles: u128,
        /// The most triangles allowed.
        limit: usize,
    },
    /// Writing failed.
    #[error("writing STL failed: {0}")]
    Io(#[from] std::io::Error),
}

/// An indexed triangle mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Vertex coordinates (x along the hull from the nose tip, y, z) (m).
    pub vertices: Vec<[f64; 3]>,
    /// Triangles as vertex indices, counter-clockwise seen from outside.
    pub triangles: Vec<[usize; 3]>,
}

fn sub(p: [f64; 3], q: [f64; 3]) -> [f64; 3] {
    [p[0] - q[0], p[1] - q[1], p[2] - q[2]]
}
fn cross(p: [f64; 3], q: [f64; 3]) -> [f64; 3] {
    [p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]]
}
fn dot(p: [f64; 3], q: [f64; 3]) -> f64 {
    p[0] * q[0] + p[1] * q[1] + p[2] * q[2]
}

/// Shares `total` intervals among weights, each at least 1 (largest remainders).
fn allocate(total: usize, w: [f64; 3]) -> [usize; 3] {
    let spare = (total - 3) as f64;
    let sum: f64 = w.iter().sum();
    let exact = w.map(|wi| spare * wi / sum);
    let mut n = exact.map(|e| e.floor() as usize);
    let mut order = [0, 1, 2];
    order.sort_by(|&i, &j| (exact[j] - exact[j].floor()).total_cmp(&(exact[i] - exact[i].floor())));
    let mut left = total - 3 - n.iter().sum::<usize>();
    for &i in order.iter().cycle() {
        if left == 0 {
            break;
        }
        n[i] += 1;
        left -= 1;
    }
    n.map(|k| k + 1)
}

/// Refuses a mesh of `n_axial` stations (tips included) and `n_circ` vertices per ring with
/// more than [`MAX_TRIANGLES`] triangles, `2 n_circ (n_axial - 2)` (counted in u128, saturating:
/// no overflow).
fn check_size(n_axial: u128, n_circ: usize) -> Result<(), StlError> {
    let triangles = 2u128.saturating_mul(n_circ as u128).saturating_mul(n_axial - 2);
    if triangles > MAX_TRIANGLES as u128 {
        return Err(StlError::TooManyTriangles {
            n_axial: usize::try_from(n_axial).unwrap_or(usize::MAX),
            n_circ,
            triangles,
            limit: MAX_TRIANGLES,
        });
    }
    Ok(())
}

impl Mesh {
    /// The hull with `n_axial >= 4` stations (the two tips included) and `n_circ >= 3` vertices
    /// per ring: `2 n_circ (n_axial - 2)` triangles.
    pub fn hull(hull: &Myring, n_axial: usize, n_circ: usize) -> Result<Self, StlError> {
        if n_axial < 4 {
            return Err(StlError::Resolution { parameter: "n_axial", value: n_axial, minimum: 4 });
        }
        if n_circ < 3 {
            return Err(StlError::Resolution { parameter: "n_circ", value: n_circ, minimum: 3 });
        }
        check_size(n_axial as u128, n_circ)?;
        let big_r = 0.5 * hull.diameter();
        let weights = [hull.nose_length().hypot(big_r), 0.25 * hull.body_length(), hull.tail_length().hypot(big_r)];
        Self::with_sections(hull, allocate(n_axial - 1, weights), n_circ)
    }

    /// The hull with explicit interval counts `[nose, body, tail]` (each >= 1) and `n_circ >= 3`.
    pub fn with_sections(hull: &Myring, intervals: [usize; 3], n_circ: usize) -> Result<Self, StlError> {
        for (parameter, value) in
            [("nose intervals", intervals[0]), ("body intervals", intervals[1]), ("tail intervals", intervals[2])]
        {
            if value < 1 {
                return Err(StlError::Resolution { parameter, value, minimum: 1 });
            }
        }
        if n_circ < 3 {
            return Err(StlError::Resolution { parameter: "n_circ", value: n_circ, minimum: 3 });
        }
        check_size(intervals.iter().map(|&k| k as u128).sum::<u128>() + 1, n_circ)?;
        // Stations (x, r) strictly between the tips.
        let mut stations = Vec::new();
        let [nn, nb, nt] = intervals;
        for i in 1..=nn {
            let p = hull.nose_point(i as f64 / nn as f64);
            stations.push((p.x, p.r));
        }
        let (x_body, _) = hull.section_range(Section::Body);
        let (x_tail, x_end) = hull.section_range(Section::Tail);
        for i in 1..=nb {
            let x = if i == nb { x_tail } else { x_body + hull.body_length() * i as f64 / nb as f64 };
            stations.push((x, 0.5 * hull.diameter()));
        }
        for i in 1..nt {
            let x = x_tail + hull.tail_length() * (0.5 * PI * i as f64 / nt as f64).sin();
            stations.push((x, hull.radius(x)));
        }
        let mut vertices = Vec::with_capacity(2 + stations.len() * n_circ);
        vertices.push([0.0, 0.0, 0.0]);
        for &(x, r) in &stations {
            for j in 0..n_circ {
                let phi = 2.0 * PI * j as f64 / n_circ as f64;
                vertices.push([x, r * phi.cos(), r * phi.sin()]);
            }
        }
        let end = vertices.len();
        vertices.push([x_end, 0.0, 0.0]);
        let ring = |k: usize, j: usize| 1 + k * n_circ + j % n_circ;
        let rings = stations.len();
        let mut triangles = Vec::with_capacity(2 * n_circ * rings);
        for j in 0..n_circ {
            triangles.push([0, ring(0, j + 1), ring(0, j)]);
        }
        for k in 0..rings - 1 {
            for j in 0..n_circ {
                let (a, b, c, d) = (ring(k, j), ring(k, j + 1), ring(k + 1, j + 1), ring(k + 1, j));
                triangles.push([a, b, c]);
                triangles.push([a, c, d]);
            }
        }
        for j in 0..n_circ {
            triangles.push([end, ring(rings - 1, j), ring(rings - 1, j + 1)]);
        }
        Ok(Self { vertices, triangles })
    }

    /// Number of triangles.
    pub fn n_triangles(&self) -> usize {
        self.triangles.len()
    }

    fn corners(&self, t: &[usize; 3]) -> [[f64; 3]; 3] {
        t.map(|i| self.vertices[i])
    }

    /// Enclosed volume by the divergence theorem, `sum p0 . (p1 x p2) / 6` [m^3] (positive for
    /// an outward-oriented closed surface).
    pub fn volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [p0, p1, p2] = self.corners(t);
                dot(p0, cross(p1, p2))
            })
            .sum::<f64>()
            / 6.0
    }

    /// Surface area [m^2].
    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [p0, p1, p2] = self.corners(t);
                let n = cross(sub(p1, p0), sub(p2, p0));
                0.5 * dot(n, n).sqrt()
            })
            .sum()
    }

    /// Unit normal of triangle `t` (zero for a degenerate triangle).
    pub fn normal(&self, t: usize) -> [f64; 3] {
        let [p0, p1, p2] = self.corners(&self.triangles[t]);
        let n = cross(sub(p1, p0), sub(p2, p0));
        let len = dot(n, n).sqrt();
        if len > 0.0 { n.map(|c| c / len) } else { [0.0; 3] }
    }

    /// Checks that every edge is shared by exactly two triangles with opposite orientation.
    pub fn check_watertight(&self) -> Result<(), StlError> {
        let mut directed: HashMap<(usize, usize), usize> = HashMap::with_capacity(3 * self.triangles.len());
        for t in &self.triangles {
            for k in 0..3 {
                *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
            }
        }
        let mut edges: Vec<_> = directed.iter().map(|(&e, &n)| (e, n)).collect();
        edges.sort_unstable();
        for ((from, to), forward) in edges {
            let backward = directed.get(&(to, from)).copied().unwrap_or(0);
            if forward != 1 || backward != 1 {
                return Err(StlError::NotWatertight { from, to, forward, backward });
            }
        }
        Ok(())
    }

    /// Size of the binary STL in bytes, `84 + 50 n_triangles`.
    pub fn binary_size(&self) -> usize {
        84 + 50 * self.triangles.len()
    }

    /// Writes binary STL (80-byte header, u32 count, 50 bytes per triangle, little endian f32).
    pub fn write_binary<W: Write>(&self, w: &mut W) -> Result<(), StlError> {
        let mut header = [b' '; 80];
        let text = b"binary STL of a Myring hull, units m, written by myring-geometry";
        header[..text.len()].copy_from_slice(text);
        w.write_all(&header)?;
        let count = u32::try_from(self.triangles.len())
            .map_err(|_| std::io::Error::new(std::io::ErrorKind::InvalidInput, "more than 2^32 - 1 triangles"))?;
        w.write_all(&count.to_le_bytes())?;
        let mut rec = [0u8; 50];
        for (i, t) in self.triangles.iter().enumerate() {
            let vals = std::iter::once(self.normal(i)).chain(self.corners(t));
            for (k, v) in vals.flatten().enumerate() {
                rec[4 * k..4 * k + 4].copy_from_slice(&(v as f32).to_le_bytes());
            }
            w.write_all(&rec)?;
        }
        Ok(())
    }

    /// Writes ASCII STL with solid name `name`.
    pub fn write_ascii<W: Write>(&self, w: &mut W, name: &str) -> Result<(), StlError> {
        writeln!(w, "solid {name}")?;
        for (i, t) in self.triangles.iter().enumerate() {
            let n = self.normal(i);
            writeln!(w, "  facet normal {:e} {:e} {:e}", n[0], n[1], n[2])?;
            writeln!(w, "    outer loop")?;
            for p in self.corners(t) {
                writeln!(w, "      vertex {:e} {:e} {:e}", p[0], p[1], p[2])?;
            }
            writeln!(w, "    endloop")?;
            writeln!(w, "  endfacet")?;
        }
        writeln!(w, "endsolid {name}")?;
        Ok(())
    }
}

/// Meshes `hull` at `n_axial x n_circ` and writes binary STL to `w`.
pub fn write_binary<W: Write>(hull: &Myring, n_axial: usize, n_circ: usize, w: &mut W) -> Result<(), StlError> {
    Mesh::hull(hull, n_axial, n_circ)?.write_binary(w)
}

/// Meshes `hull` at `n_axial x n_circ` and writes ASCII STL (solid `myring_hull`) to `w`.
pub fn write_ascii<W: Write>(hull: &Myring, n_axial: usize, n_circ: usize, w: &mut W) -> Result<(), StlError> {
    Mesh::hull(hull, n_axial, n_circ)?.write_ascii(w, "myring_hull")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn allocation_sums_and_respects_the_minimum() {
        for total in 3..50 {
            let n = allocate(total, [1.0, 10.0, 0.5]);
            assert_eq!(n.iter().sum::<usize>(), total);
            assert!(n.iter().all(|&k| k >= 1));
        }
    }

    #[test]
    fn resolutions_below_the_minimum_are_refused_by_name() {
        let h = Myring::hulke();
        assert!(Mesh::hull(&h, 3, 16).unwrap_err().to_string().contains("n_axial"));
        assert!(Mesh::hull(&h, 10, 2).unwrap_err().to_string().contains("n_circ"));
        assert!(Mesh::with_sections(&h, [1, 0, 1], 8).unwrap_err().to_string().contains("body intervals"));
    }

    /// A huge but finite mesh is refused before anything is allocated, naming both counts, the
    /// triangle count and the limit; the limit itself is counted right.
    #[test]
    fn huge_meshes_are_refused_by_name() {
        let h = Myring::hulke();
        let e = Mesh::hull(&h, 1_000_000, 100_000).unwrap_err();
        assert!(
            matches!(
                e,
                StlError::TooManyTriangles {
                    n_axial: 1_000_000,
                    n_circ: 100_000,
                    triangles: 199_999_600_000,
                    limit: MAX_TRIANGLES
                }
            ),
            "{e:?}"
        );
        let text = e.to_string();
        for part in ["n_axial = 1000000", "n_circ = 100000", "199999600000 triangles", "limit of 20000000"] {
            assert!(text.contains(part), "{text}");
        }
        // No overflow for absurd counts.
        assert!(matches!(Mesh::hull(&h, usize::MAX, usize::MAX), Err(StlError::TooManyTriangles { .. })));
        assert!(matches!(
            Mesh::with_sections(&h, [usize::MAX, usize::MAX, usize::MAX], 3),
            Err(StlError::TooManyTriangles { n_axial: usize::MAX, .. })
        ));
        let mut sink = std::io::sink();
        assert!(matches!(write_binary(&h, 10_000_002, 1, &mut sink), Err(StlError::Resolution { .. })));
        assert!(matches!(write_binary(&h, 3_333_336, 3, &mut sink), Err(StlError::TooManyTriangles { .. })));
        // 2 x 4 x (2_500_002 - 2) = 20_000_000 triangles: exactly the limit.
        assert!(check_size(2_500_002, 4).is_ok());
        assert!(check_size(2_500_003, 4).is_err());
        assert_eq!(Mesh::hull(&h, 200, 64).unwrap().n_triangles(), 2 * 64 * 198);
    }
}
