//! `cargo bench -p ride-time --bench evaluate`: issue 14's target, an hour of four channels at
//! 1 kHz (14.4 M samples) read from CSV and evaluated (filter method) in under 2 s, in constant
//! memory. The CSV is written to a temporary file first (not timed); then the reader alone, and the
//! reader with the evaluation (four channels: seat x, y, z and the floor z as a seat pair with its
//! Welch transmissibility) are timed, best of `REPEATS`.
use std::io::Write;
use std::time::Instant;

use ride_time::{
    evaluate_recording, Axis, ChannelSpec, EvaluationConfig, ReadOptions, RecordingReader,
    SeatPair, WeightingMethod,
};

/// Sizes, in one place.
const FS_HZ: f64 = 1000.0;
const DURATION_S: f64 = 3600.0;
const REPEATS: usize = 3;

fn main() {
    let rows = (FS_HZ * DURATION_S) as usize;
    let path = std::env::temp_dir().join(format!("ride-bench-evaluate-{}.csv", std::process::id()));
    let t = Instant::now();
    write_recording(&path, rows).expect("temporary file");
    let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    println!(
        "recording: {rows} rows × 4 channels at {FS_HZ} Hz ({} M samples), {:.1} MB, written in {:.2} s",
        4 * rows / 1_000_000,
        bytes as f64 / 1e6,
        t.elapsed().as_secs_f64()
    );
    let options = ReadOptions::default();
    let mut best_read = f64::INFINITY;
    let mut best_read_cpu = f64::INFINITY;
    for _ in 0..REPEATS {
        let (t, cpu) = (Instant::now(), cpu_s());
        let mut r = RecordingReader::open(&path, &options).expect("readable");
        let mut sum = 0.0;
        while let Some(row) = r.next_row().expect("valid") {
            sum += row[0];
        }
        r.finish().expect("valid");
        best_read = best_read.min(t.elapsed().as_secs_f64());
        best_read_cpu = best_read_cpu.min(cpu_s() - cpu);
        std::hint::black_box(sum);
    }
    println!(
        "read only:        best {:.3} s wall ({:.2} s CPU), {:.1} M samples/s",
        best_read,
        best_read_cpu,
        4.0 * rows as f64 / best_read / 1e6
    );
    let config = EvaluationConfig {
        seat: Some(SeatPair {
            surface: "seat_z".into(),
            base: "floor_z".into(),
            segment_samples: None,
        }),
        ..EvaluationConfig::new(vec![
            ChannelSpec::new("seat_x", Axis::X),
            ChannelSpec::new("seat_y", Axis::Y),
            ChannelSpec::new("seat_z", Axis::Z),
            ChannelSpec::new("floor_z", Axis::Z),
        ])
    };
    let mut best = f64::INFINITY;
    let mut best_cpu = f64::INFINITY;
    let mut last = None;
    for _ in 0..REPEATS {
        let (t, cpu) = (Instant::now(), cpu_s());
        let r = RecordingReader::open(&path, &options).expect("readable");
        let e = evaluate_recording(r, &config).expect("evaluates");
        best = best.min(t.elapsed().as_secs_f64());
        best_cpu = best_cpu.min(cpu_s() - cpu);
        last = Some(e);
    }
    let e = last.expect("ran");
    println!(
        "read + evaluate:  best {:.3} s wall ({:.2} s CPU), {:.1} M samples/s ({:.0} ns per row of 4); target < 2 s",
        best,
        best_cpu,
        4.0 * rows as f64 / best / 1e6,
        best / rows as f64 * 1e9
    );
    println!(
        "peak resident memory of the whole run: {} (constant: the reader and the filter method store nothing)",
        peak_rss().unwrap_or_else(|| "unknown".into())
    );
    for c in &e.channels {
        println!(
            "  {}: {} a_w {:.4} m/s², VDV {:.3} m/s^1.75, MTVV {:.4} m/s², crest {:.2}",
            c.name, c.weighting, c.a_w_m_s2, c.vdv_m_s1_75, c.mtvv_m_s2, c.crest_factor
        );
    }
    if let Some(s) = &e.seat {
        println!(
            "  SEAT% {:.2}, {} Welch segments",
            s.seat_percent.unwrap_or(f64::NAN),
            s.transmissibility.segments
        );
    }
    // The fft method stores the record (once: it is the slow, memory-bound alternative).
    let fft = EvaluationConfig {
        method: WeightingMethod::Fft,
        ..config
    };
    let (t, cpu) = (Instant::now(), cpu_s());
    let r = RecordingReader::open(&path, &options).expect("readable");
    let f = evaluate_recording(r, &fft).expect("evaluates");
    println!(
        "fft method:       {:.3} s wall ({:.2} s CPU); peak resident memory now {}",
        t.elapsed().as_secs_f64(),
        cpu_s() - cpu,
        peak_rss().unwrap_or_else(|| "unknown".into())
    );
    for (a, b) in e.channels.iter().zip(&f.channels) {
        println!(
            "  {}: a_w filter/fft − 1 = {:+.2e}",
            a.name,
            a.a_w_m_s2 / b.a_w_m_s2 - 1.0
        );
    }
    let _ = std::fs::remove_file(&path);
}

/// User + system CPU time of this process, s (Linux `/proc/self/stat`, 100 ticks/s; 0 elsewhere).
fn cpu_s() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the parenthesised command name: utime and stime are the 12th and 13th.
    let after = stat.rsplit_once(')').map_or("", |(_, rest)| rest);
    let f: Vec<f64> = after
        .split_whitespace()
        .skip(11)
        .take(2)
        .filter_map(|x| x.parse().ok())
        .collect();
    f.iter().sum::<f64>() / 100.0
}

/// The peak resident set (`VmHWM` of `/proc/self/status`), when the system tells.
fn peak_rss() -> Option<String> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    Some(line["VmHWM:".len()..].trim().to_string())
}

/// A synthetic hour: `time_s` with three decimals (exact at 1 kHz), four channels of a few sines
/// and a pseudo-random part written with six significant digits, as a data logger writes them.
fn write_recording(path: &std::path::Path, rows: usize) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(path)?);
    writeln!(f, "# synthetic hour for benches/evaluate.rs")?;
    writeln!(f, "time_s,seat_x_m_s2,seat_y_m_s2,seat_z_m_s2,floor_z_m_s2")?;
    let mut state = 0x2631_u64;
    let mut noise = || {
        // xorshift64*: enough for a benchmark's noise.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for k in 0..rows {
        let t = k as f64 / FS_HZ;
        let w = 2.0 * std::f64::consts::PI * t;
        let floor = 0.8 * (1.5 * w).sin() + 0.3 * (9.0 * w).sin() + 0.2 * noise();
        let seat = 0.6 * (1.5 * w + 0.3).sin() + 0.1 * (9.0 * w).sin() + 0.1 * noise();
        let x = 0.2 * (0.7 * w).sin() + 0.1 * noise();
        let y = 0.15 * (1.1 * w).sin() + 0.1 * noise();
        writeln!(f, "{t:.3},{x:.6},{y:.6},{seat:.6},{floor:.6}")?;
    }
    f.flush()
}
