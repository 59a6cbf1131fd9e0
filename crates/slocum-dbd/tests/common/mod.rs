//! A writer of Slocum binary files for the tests, from the format specification: the header,
//! the sensor list (in the file or factored out), the known-bytes cycle, data cycles and the
//! end tag; LZ4 blocks for the compressed kinds.
#![allow(dead_code)]

/// One sensor: name, units, bytes per value.
pub type Spec = (&'static str, &'static str, usize);

/// A file being written.
pub struct Writer {
    pub sensors: Vec<Spec>,
    pub little_endian: bool,
    pub factored: bool,
    pub crc: String,
    pub segment: String,
    pub cycles: Vec<Vec<Option<f64>>>,
}

impl Writer {
    pub fn new(sensors: Vec<Spec>) -> Self {
        Self {
            sensors,
            little_endian: false,
            factored: false,
            crc: "0a1b2c3d".into(),
            segment: "unit-2026-001-0-0".into(),
            cycles: Vec::new(),
        }
    }

    /// A data cycle: `Some(v)` a new value (or the same value, state 1, when `v` equals the
    /// sensor's previous value), `None` not updated.
    pub fn cycle(mut self, values: Vec<Option<f64>>) -> Self {
        assert_eq!(values.len(), self.sensors.len());
        self.cycles.push(values);
        self
    }

    /// The sensor-list lines, as in the file and in the cache file.
    pub fn list(&self) -> String {
        self.sensors
            .iter()
            .enumerate()
            .map(|(i, (name, units, bytes))| format!("s: T {i:4} {i:4} {bytes} {name} {units}\n"))
            .collect()
    }

    fn put(&self, out: &mut Vec<u8>, bytes: usize, v: f64) {
        let le = self.little_endian;
        match bytes {
            1 => out.push(v as i8 as u8),
            2 => out.extend(if le { (v as i16).to_le_bytes() } else { (v as i16).to_be_bytes() }),
            4 => out.extend(if le { (v as f32).to_le_bytes() } else { (v as f32).to_be_bytes() }),
            8 => out.extend(if le { v.to_le_bytes() } else { v.to_be_bytes() }),
            _ => unreachable!(),
        }
    }

    /// The uncompressed file for extension `ext` (e.g. `sbd`).
    pub fn bytes(&self, ext: &str) -> Vec<u8> {
        let n = self.sensors.len();
        let mut out = format!(
            "dbd_label:    DBD(dinkum_binary_data)file\nencoding_ver:    5\nnum_ascii_tags:    14\nall_sensors:    T\n\
             the8x3_filename:    01230000\nfull_filename:    {}\nfilename_extension:    {ext}\nmission_name:    UNIT.MI\n\
             fileopen_time:    Thu_Jan_01_00:00:00_2026\ntotal_num_sensors:    {n}\nsensors_per_cycle:    {n}\n\
             state_bytes_per_cycle:    {}\nsensor_list_crc:    {}\nsensor_list_factored:    {}\n",
            self.segment,
            n.div_ceil(4),
            self.crc,
            u8::from(self.factored)
        )
        .into_bytes();
        if !self.factored {
            out.extend(self.list().into_bytes());
        }
        out.extend(b"sa");
        self.put(&mut out, 2, f64::from(0x1234));
        out.extend(if self.little_endian { 123.456f32.to_le_bytes() } else { 123.456f32.to_be_bytes() });
        self.put(&mut out, 8, 123456789.12345);
        let mut last = vec![None; n];
        for c in &self.cycles {
            out.push(b'd');
            let mut state = vec![0u8; n.div_ceil(4)];
            let mut values = Vec::new();
            for (i, v) in c.iter().enumerate() {
                let s = match v {
                    None => 0,
                    Some(x) if last[i] == Some(*x) => 1,
                    Some(x) => {
                        self.put(&mut values, self.sensors[i].2, *x);
                        last[i] = Some(*x);
                        2
                    }
                };
                state[i / 4] |= s << (6 - 2 * (i % 4));
            }
            out.extend(state);
            out.extend(values);
        }
        out.push(b'X');
        out
    }
}

/// The compressed form: LZ4 blocks of at most `block` input bytes, each after its size as a
/// big-endian 16-bit integer.
pub fn compress(bytes: &[u8], block: usize) -> Vec<u8> {
    let mut out = Vec::new();
    for chunk in bytes.chunks(block) {
        let c = lz4_flex::block::compress(chunk);
        out.extend((c.len() as u16).to_be_bytes());
        out.extend(c);
    }
    out
}

/// A fresh folder under the target directory's temporary space.
pub fn temp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("slocum-dbd-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
