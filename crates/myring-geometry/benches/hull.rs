//! Hull hydrostatics by adaptive quadrature and the STL mesh at the CLI's default resolution.
use criterion::{Criterion, criterion_group, criterion_main};
use myring_geometry::hydrostatics::{Hydrostatics, area_integral, disc_integral};
use myring_geometry::stl::{self, Mesh};
use myring_geometry::{Myring, Quadrature, Section};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let h = Myring::hulke();
    let q = Quadrature::default();
    c.bench_function("volume_and_wetted_area_1e-12", |b| {
        b.iter(|| {
            let mut v = 0.0;
            let mut s = 0.0;
            for sec in Section::ALL {
                v += disc_integral(black_box(&h), sec, |_| 1.0, &q, "volume").unwrap().value;
                s += area_integral(black_box(&h), sec, &q).unwrap().value;
            }
            (v, s)
        })
    });
    c.bench_function("hydrostatics_1e-12", |b| b.iter(|| Hydrostatics::new(black_box(&h)).unwrap()));
    c.bench_function("stl_mesh_200x64", |b| b.iter(|| Mesh::hull(black_box(&h), 200, 64).unwrap()));
    let mut buf = Vec::with_capacity(Mesh::hull(&h, 200, 64).unwrap().binary_size());
    c.bench_function("stl_mesh_and_binary_write_200x64", |b| {
        b.iter(|| {
            buf.clear();
            stl::write_binary(black_box(&h), 200, 64, &mut buf).unwrap();
            buf.len()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
