//! Outputs survive interruption and a full disk, and simulate runs in bounded memory
//! (issue #15): under the target name there is only ever no file, the old one, or the
//! complete new one.

use rand::{Rng, SeedableRng};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use tempfile::TempDir;

const INTERRUPTIONS: usize = 20;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_waterjoint"))
}

fn run(args: &[&str]) -> (i32, String) {
    let out = bin().args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Every file under `dir` (name -> bytes); None when `dir` does not exist.
fn snapshot(dir: &Path) -> Option<BTreeMap<String, Vec<u8>>> {
    let entries = std::fs::read_dir(dir).ok()?;
    Some(entries.map(|e| e.unwrap()).map(|e| (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap())).collect())
}

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

/// A joint input of `rows` rows, 0.1 ms apart, the command switching every 2 s.
fn write_input(path: &Path, rows: usize) {
    use std::io::Write;
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    writeln!(f, "time,u").unwrap();
    for k in 0..rows {
        writeln!(f, "{:.4},{}", k as f64 * 1e-4, if (k / 20_000) % 2 == 0 { 0.1 } else { -0.1 }).unwrap();
    }
}

/// Runs `args` `INTERRUPTIONS` times, each interrupted with SIGINT at a random time within
/// 1.2 times the full run's `wall` (every other one in its last third, where a program
/// that writes at the end writes), preparing with `before` and checking with `after`.
fn interrupt_repeatedly(args: &[&str], wall: Duration, mut before: impl FnMut(usize), mut after: impl FnMut(usize, i32)) {
    let seed: u64 = rand::rng().random();
    println!("interruption seed {seed}, full run {wall:?}");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut interrupted = 0;
    for k in 0..INTERRUPTIONS {
        before(k);
        let mut child = bin().args(args).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
        std::thread::sleep(wall.mul_f64(if k % 4 < 2 { rng.random_range(0.0..1.2) } else { rng.random_range(0.7..1.05) }));
        Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
        let code = child.wait().unwrap().code().unwrap_or(-1);
        assert!(code == 0 || code == 130 || code == -1, "run {k} (seed {seed}): exit {code}");
        interrupted += (code != 0) as usize;
        after(k, code);
    }
    assert!(interrupted >= INTERRUPTIONS / 4, "only {interrupted} runs were interrupted (seed {seed})");
}

#[test]
fn interrupted_simulate_leaves_old_or_complete_output() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let input = d.join("in.csv");
    write_input(&input, 200_000);
    let (out, reference) = (d.join("out.csv"), d.join("reference.csv"));
    // A row per input row: a large output, long to write.
    let start = Instant::now();
    let (code, text) = run(&["simulate", "--input", s(&input), "--out", s(&reference), "--step", "1e-4"]);
    assert_eq!(code, 0, "{text}");
    let wall = start.elapsed();
    let complete = std::fs::read(&reference).unwrap();
    let args = ["simulate", "--input", s(&input), "--out", s(&out), "--step", "1e-4"];
    interrupt_repeatedly(
        &args,
        wall,
        |k| {
            // Every other run starts without a file, the others from an old one.
            if k % 2 == 0 {
                std::fs::remove_file(&out).ok();
            } else {
                std::fs::write(&out, "old").unwrap();
            }
        },
        |k, code| {
            match std::fs::read(&out) {
                Err(_) => assert!(k % 2 == 0 && code != 0, "run {k}: output vanished"),
                Ok(bytes) if bytes == b"old" => assert!(k % 2 == 1 && code != 0, "run {k}: old file after exit {code}"),
                Ok(bytes) => assert!(bytes == complete, "run {k}: a truncated or corrupt output ({} of {} bytes)", bytes.len(), complete.len()),
            }
            assert_eq!(names(d).len(), 3 - (k % 2 == 0 && !out.exists()) as usize, "run {k}: temporaries left: {:?}", names(d));
        },
    );
}

#[test]
fn interrupted_report_leaves_old_or_complete_report() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let (joint, valve) = (d.join("joint.csv"), d.join("valve.csv"));
    assert_eq!(run(&["record", "--duration", "2", "--seed", "4", "--out", s(&joint)]).0, 0);
    assert_eq!(run(&["record", "--preset", "cea_pressure_valve", "--duration", "3", "--out", s(&valve)]).0, 0);
    let (old_dir, new_dir, report) = (d.join("old"), d.join("new"), d.join("reports").join("report"));
    assert_eq!(run(&["diagnose", s(&valve), "--report", s(&old_dir)]).0, 0);
    let start = Instant::now();
    assert_eq!(run(&["diagnose", s(&joint), "--report", s(&new_dir)]).0, 0);
    let wall = start.elapsed();
    let (old, new) = (snapshot(&old_dir).unwrap(), snapshot(&new_dir).unwrap());
    std::fs::create_dir(d.join("reports")).unwrap();
    let args = ["diagnose", s(&joint), "--report", s(&report)];
    interrupt_repeatedly(
        &args,
        wall,
        |k| {
            std::fs::remove_dir_all(&report).ok();
            if k % 2 == 1 {
                Command::new("cp").args(["-r", s(&old_dir), s(&report)]).status().unwrap();
            }
        },
        |k, code| {
            match snapshot(&report) {
                None => assert!(k % 2 == 0 && code != 0, "run {k}: report vanished"),
                Some(files) if files == old => assert!(k % 2 == 1 && code != 0, "run {k}: old report after exit {code}"),
                Some(files) => assert!(files == new, "run {k}: an incomplete report: {:?}", files.keys().collect::<Vec<_>>()),
            }
            assert!(names(&d.join("reports")).len() <= 1, "run {k}: temporaries left: {:?}", names(&d.join("reports")));
        },
    );
}

/// A small tmpfs, unmounted on drop; None (with the reason printed) where mounting is not allowed.
struct SmallDisk(PathBuf, #[allow(dead_code)] TempDir);

impl SmallDisk {
    fn mount(size: &str) -> Option<SmallDisk> {
        let dir = TempDir::new().unwrap();
        let out = Command::new("mount").args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs", s(dir.path())]).output();
        match out {
            Ok(o) if o.status.success() => Some(SmallDisk(dir.path().to_path_buf(), dir)),
            Ok(o) => {
                println!("skipping the full-disk test: cannot mount a tmpfs: {}", String::from_utf8_lossy(&o.stderr).trim());
                None
            }
            Err(e) => {
                println!("skipping the full-disk test: cannot run mount: {e}");
                None
            }
        }
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        Command::new("umount").arg(&self.0).status().ok();
    }
}

#[test]
fn a_full_disk_leaves_the_old_outputs() {
    let Some(disk) = SmallDisk::mount("192k") else { return };
    let full = &disk.0;
    let dir = TempDir::new().unwrap();
    let input = dir.path().join("in.csv");
    write_input(&input, 20_000);
    let rec = dir.path().join("rec.csv");
    assert_eq!(run(&["record", "--duration", "2", "--out", s(&rec)]).0, 0);

    let out = full.join("out.csv");
    std::fs::write(&out, "old").unwrap();
    let (code, text) = run(&["simulate", "--input", s(&input), "--out", s(&out)]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("No space left on device") && text.contains("left as it was"), "{text}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");

    let copy = full.join("copy.csv");
    let (code, text) = run(&["record", "--duration", "2", "--out", s(&copy), "--truth", s(&full.join("truth.json"))]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("No space left on device"), "{text}");
    assert!(!copy.exists());

    let report = full.join("report");
    std::fs::create_dir(&report).unwrap();
    std::fs::write(report.join("index.html"), "old").unwrap();
    let (code, text) = run(&["diagnose", s(&rec), "--report", s(&report)]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("No space left on device") || text.contains("os error 28"), "{text}");
    assert_eq!(names(&report), ["index.html"]);
    assert_eq!(std::fs::read_to_string(report.join("index.html")).unwrap(), "old");
    assert_eq!(names(full), ["out.csv", "report"], "temporaries left on the full disk");
}

#[test]
fn simulate_streams_in_bounded_memory() {
    let time = Path::new("/usr/bin/time");
    if !time.exists() {
        println!("skipping the memory test: /usr/bin/time is missing (apt-get install time)");
        return;
    }
    let dir = TempDir::new().unwrap();
    let input = dir.path().join("in.csv");
    write_input(&input, 8_000_000);
    let out = dir.path().join("out.csv");
    let result = Command::new(time)
        .arg("-v")
        .arg(env!("CARGO_BIN_EXE_waterjoint"))
        .args(["simulate", "--input", s(&input), "--out", s(&out), "--step", "0.01"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "{text}");
    let kbytes: f64 = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("Maximum resident set size (kbytes):"))
        .expect("time -v reports the peak RSS")
        .trim()
        .parse()
        .unwrap();
    println!("simulate of 8e6 input rows: peak RSS {:.1} MB", kbytes / 1024.0);
    assert!(kbytes < 100.0 * 1024.0, "peak RSS {kbytes} kB");
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), 80_001);
}
