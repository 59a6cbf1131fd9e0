//! The STL mesh: closed and outward oriented, its volume and area converge at second order to
//! the quadrature values, and the binary/ASCII writers produce the documented layouts.
use approx::assert_relative_eq;
use myring_geometry::stl::{self, Mesh, StlError};
use myring_geometry::{Hydrostatics, Myring};

fn hulls() -> Vec<Myring> {
    vec![
        Myring::hulke(),
        Myring::new(0.2, 1.0, 0.5, 0.3, 2.0, 20f64.to_radians()).unwrap(),
        Myring::new(0.05, 0.3, 0.08, 0.1, 0.7, 40f64.to_radians()).unwrap(),
    ]
}

#[test]
fn meshes_are_watertight_and_outward_oriented() {
    for h in hulls() {
        for (na, nc) in [(4, 3), (10, 8), (60, 24)] {
            let m = Mesh::hull(&h, na, nc).unwrap();
            m.check_watertight().unwrap();
            assert_eq!(m.n_triangles(), 2 * nc * (na - 2));
            assert!(m.volume() > 0.0);
            // Outward: the normal of every facet points away from the axis (radial component > 0:
            // the profile's outward normal (-r', 1)/sqrt(1 + r'^2) always has one).
            for (i, t) in m.triangles.iter().enumerate() {
                let c: [f64; 3] = [0, 1, 2].map(|k| t.iter().map(|&v| m.vertices[v][k]).sum::<f64>() / 3.0);
                let n = m.normal(i);
                assert!(n[1] * c[1] + n[2] * c[2] > 0.0, "facet {i} points inwards");
            }
        }
    }
}

#[test]
fn broken_meshes_are_detected() {
    let m = Mesh::hull(&Myring::hulke(), 10, 8).unwrap();
    let mut hole = m.clone();
    hole.triangles.remove(17);
    assert!(matches!(hole.check_watertight(), Err(StlError::NotWatertight { .. })));
    let mut flipped = m.clone();
    flipped.triangles[5].swap(0, 1);
    let e = flipped.check_watertight().unwrap_err().to_string();
    assert!(e.contains("not watertight"), "{e}");
}

#[test]
fn mesh_volume_and_area_converge_at_second_order() {
    // Chords of a curve smooth in its station parameter and inscribed polygons both leave
    // O(h^2) errors. Doubling every interval count and n_circ must divide the error by ~4:
    // observed orders within 2 +- 0.15 on levels fine enough to be asymptotic.
    for h in hulls() {
        let hs = Hydrostatics::new(&h).unwrap();
        let errs: Vec<(f64, f64)> = [1, 2, 4, 8]
            .into_iter()
            .map(|k| {
                let m = Mesh::with_sections(&h, [8 * k, 4 * k, 8 * k], 16 * k).unwrap();
                ((m.volume() - hs.volume).abs(), (m.area() - hs.wetted_area).abs())
            })
            .collect();
        for w in errs.windows(2).skip(1) {
            let (pv, pa) = ((w[0].0 / w[1].0).log2(), (w[0].1 / w[1].1).log2());
            assert!((pv - 2.0).abs() < 0.15 && (pa - 2.0).abs() < 0.15, "orders {pv} {pa} for {h:?}");
        }
        // And the default resolution is close: 200 x 64 within 0.3 % of the volume.
        let m = Mesh::hull(&h, stl::DEFAULT_N_AXIAL, stl::DEFAULT_N_CIRC).unwrap();
        assert!((m.volume() / hs.volume - 1.0).abs() < 3e-3);
    }
}

#[test]
fn stations_cluster_at_the_nose_tip_and_the_tail_end() {
    let h = Myring::hulke();
    let m = Mesh::with_sections(&h, [10, 4, 10], 8).unwrap();
    let xs: Vec<f64> = (0..24).map(|k| m.vertices[1 + 8 * k][0]).collect();
    let a = h.nose_length();
    // Nose, n = 3: first station at a (1/10)^3, far below the uniform a/10.
    assert_relative_eq!(xs[0], a * 1e-3, max_relative = 1e-12);
    assert_relative_eq!(xs[9], a, max_relative = 1e-15);
    assert_relative_eq!(xs[13], a + h.body_length(), max_relative = 1e-15);
    // Tail: the last interval is shorter than the first.
    let (first, last) = (xs[14] - xs[13], h.length() - xs[23]);
    assert!(last < 0.2 * first, "{first} {last}");
}

#[test]
fn binary_stl_layout_and_round_trip() {
    let h = Myring::hulke();
    let m = Mesh::hull(&h, 30, 12).unwrap();
    let mut buf = Vec::new();
    stl::write_binary(&h, 30, 12, &mut buf).unwrap();
    assert_eq!(buf.len(), 84 + 50 * m.n_triangles());
    assert_eq!(buf.len(), m.binary_size());
    assert!(!buf.starts_with(b"solid"), "a binary header must not look like ASCII STL");
    assert_eq!(u32::from_le_bytes(buf[80..84].try_into().unwrap()) as usize, m.n_triangles());
    let f = |off: usize| f32::from_le_bytes(buf[off..off + 4].try_into().unwrap());
    for (i, t) in m.triangles.iter().enumerate() {
        let rec = 84 + 50 * i;
        let n = m.normal(i);
        for k in 0..3 {
            assert_eq!(f(rec + 4 * k), n[k] as f32);
        }
        for (c, &v) in t.iter().enumerate() {
            for k in 0..3 {
                assert_eq!(f(rec + 12 + 12 * c + 4 * k), m.vertices[v][k] as f32);
            }
        }
        assert_eq!(&buf[rec + 48..rec + 50], &[0, 0]);
    }
}

#[test]
fn ascii_stl_layout() {
    let h = Myring::hulke();
    let mut buf = Vec::new();
    stl::write_ascii(&h, 20, 8, &mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let n = 2 * 8 * 18;
    assert!(text.starts_with("solid myring_hull\n") && text.ends_with("endsolid myring_hull\n"));
    assert_eq!(text.matches("facet normal").count(), n);
    assert_eq!(text.matches("vertex").count(), 3 * n);
    // The vertices read back give the same mesh volume (to the printed precision).
    let vals: Vec<f64> = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("vertex "))
        .flat_map(|l| l.split_whitespace().map(|v| v.parse::<f64>().unwrap()).collect::<Vec<_>>())
        .collect();
    let vol: f64 = vals
        .chunks(9)
        .map(|p| {
            let (a, b, c) = ([p[0], p[1], p[2]], [p[3], p[4], p[5]], [p[6], p[7], p[8]]);
            a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) + a[2] * (b[0] * c[1] - b[1] * c[0])
        })
        .sum::<f64>()
        / 6.0;
    assert_relative_eq!(vol, Mesh::hull(&h, 20, 8).unwrap().volume(), max_relative = 1e-12);
}

#[test]
fn write_errors_are_reported() {
    struct Full;
    impl std::io::Write for Full {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::other("disk full"))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }
    let e = stl::write_binary(&Myring::hulke(), 10, 8, &mut Full).unwrap_err();
    assert!(e.to_string().contains("disk full"), "{e}");
}
