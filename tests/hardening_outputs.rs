//! Regression tests of the hostile-input campaign (issue 9) on output paths: links, device
//! files, redirects, directories swapped in whole, a killed command, a read-only output.

use crate::cli::{cabledamp, case_path, read_json, succeeds};
use crate::hardening::{SMALL_SWEEP, run_args, run_into, shell, stderr_of, with};
use std::fs;
use std::path::Path;

#[test]
fn field_outputs_follow_links_and_never_replace_devices() {
    // 11, 13.
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("real.csv");
    fs::write(&real, "old").unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink("real.csv", &link).unwrap();
    run_args(&with(&SMALL_SWEEP, &["--field", link.to_str().unwrap()]));
    assert!(
        fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(fs::read_to_string(&real).unwrap().starts_with("position,"));

    let r = run_args(&with(&SMALL_SWEEP, &["--field", "/dev/null"]));
    assert_eq!(r.status.code(), Some(0), "{}", stderr_of(&r));
    assert!(!fs::metadata("/dev/null").unwrap().is_file());
    if Path::new("/dev/full").exists() {
        let r = run_args(&with(&SMALL_SWEEP, &["--field", "/dev/full"]));
        assert_eq!(r.status.code(), Some(2));
        assert!(!fs::metadata("/dev/full").unwrap().is_file());
    }

    let d = dir.path().join("d");
    fs::create_dir(&d).unwrap();
    let r = run_args(&with(&SMALL_SWEEP, &["--field", d.to_str().unwrap()]));
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr_of(&r).contains("is a directory"));
    assert_eq!(fs::read_dir(&d).unwrap().count(), 0);

    // `-`: the field on stdout, the report on stderr.
    let r = run_args(&with(&SMALL_SWEEP, &["--field", "-"]));
    assert!(String::from_utf8_lossy(&r.stdout).starts_with("position,"));
    assert!(stderr_of(&r).contains("best designs"));

    // frf: a bad second path leaves no first file.
    let c = dir.path().join("c.csv");
    let s = dir.path().join("nodir/s.svg");
    let r = cabledamp(&[
        "frf",
        "--curve",
        c.to_str().unwrap(),
        "--svg",
        s.to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr_of(&r).contains("--svg"));
    assert!(!c.exists());
}

#[test]
fn output_directories_are_swapped_in_whole() {
    // 12, 13.
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("o");
    fs::create_dir_all(o.join("spec.md")).unwrap();
    let r = cabledamp(&[
        "run",
        "--quiet",
        "--backend",
        "cpu",
        "--out",
        o.to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr_of(&r).contains("did not write"), "{}", stderr_of(&r));
    assert!(o.join("spec.md").is_dir());
    assert_eq!(fs::read_dir(&o).unwrap().count(), 1);

    // A bridge output replaced by a single-cable one keeps none of the bridge's plots.
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    succeeds(&[
        "run",
        &case_path("fan-bridge"),
        "--quiet",
        "--backend",
        "cpu",
        "--out",
        o,
    ]);
    assert!(fs::read_dir(&out).unwrap().count() > 100);
    succeeds(&["run", "--quiet", "--backend", "cpu", "--out", o]);
    let names: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.starts_with('S')), "{names:?}");
    assert_eq!(names.len(), 11, "{names:?}");

    // Two runs at once into one directory: one run's output, whole.
    let both = dir.path().join("both");
    let b = both.to_str().unwrap().to_string();
    let cases = [case_path("example-mid-span"), case_path("viscous-2pct")];
    let handles: Vec<_> = cases
        .iter()
        .map(|c| {
            let (c, b) = (c.clone(), b.clone());
            std::thread::spawn(move || {
                cabledamp(&["run", &c, "--quiet", "--backend", "cpu", "--out", &b])
            })
        })
        .collect();
    for h in handles {
        let _ = h.join();
    }
    let marker = fs::read_to_string(both.join(".cabledamp-output")).unwrap();
    let spec = read_json(&both.join("spec.json"));
    let kind = spec["devices"][0]["device"]["kind"]
        .as_str()
        .or_else(|| spec["device"]["kind"].as_str())
        .unwrap()
        .to_string();
    let tmd_run = marker.contains("example-mid-span");
    assert_eq!(kind == "tmd", tmd_run, "marker {marker} vs spec {kind}");
    assert_eq!(both.join("design-frequency.svg").exists(), tmd_run);
    // Nothing left beside it.
    let leftovers: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().contains("cabledamp-tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");

    // An unwritable place is found before the optimisation.
    let r = cabledamp(&[
        "run",
        "--quiet",
        "--backend",
        "cpu",
        "--out",
        "/proc/nope/o",
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(r.stdout.is_empty());
}

#[test]
fn outputs_respect_redirects_foreign_files_and_the_current_directory() {
    // Round 2, items 12, 13, 16.
    let dir = tempfile::tempdir().unwrap();
    let sh = |script: &str| shell(dir.path(), script);
    let sweep = SMALL_SWEEP.join(" ");
    // 12: a path naming an open descriptor writes through it: `>> log` keeps the log (it was
    // replaced), a pipe gets the field (it exited 2 with a nonsense path).
    fs::write(dir.path().join("log.txt"), "log start\n").unwrap();
    for path in ["/dev/stdout", "/proc/self/fd/1", "/dev/fd/1"] {
        let r = sh(&format!("\"$B\" {sweep} --field {path} >> log.txt"));
        assert_eq!(r.status.code(), Some(0), "{path}: {}", stderr_of(&r));
        let r = sh(&format!(
            "\"$B\" {sweep} --field {path} | grep -c '^0\\.[0-9]*,0.02,'"
        ));
        assert_eq!(r.status.code(), Some(0), "{path}: {}", stderr_of(&r));
        assert_eq!(String::from_utf8_lossy(&r.stdout).trim(), "9", "{path}");
    }
    let log = fs::read_to_string(dir.path().join("log.txt")).unwrap();
    assert!(log.starts_with("log start\nposition,"), "{log}");
    assert_eq!(log.matches("position,").count(), 3, "{log}");
    let r = sh(&format!(
        "\"$B\" {sweep} --field /dev/stderr 2>&1 >/dev/null | grep -c '^0\\.[0-9]*,0.02,'"
    ));
    assert_eq!(String::from_utf8_lossy(&r.stdout).trim(), "9");

    // 13: a file a user added to an earlier output is never deleted by the next run.
    let out = dir.path().join("o");
    assert!(run_into(&case_path("viscous-2pct"), &out).status.success());
    fs::write(out.join("notes.txt"), "mine").unwrap();
    let r = run_into(&case_path("viscous-2pct"), &out);
    assert_eq!(r.status.code(), Some(2));
    assert!(stderr_of(&r).contains("notes.txt"), "{}", stderr_of(&r));
    assert_eq!(fs::read_to_string(out.join("notes.txt")).unwrap(), "mine");
    fs::remove_file(out.join("notes.txt")).unwrap();
    assert!(run_into(&case_path("viscous-2pct"), &out).status.success());

    // 16: a long valid name (the temporary's was over 255 bytes); `.` is refused before the
    // optimisation (it computed, then failed); two first runs into one new directory both
    // succeed, one output whole.
    let long = dir.path().join("x".repeat(250));
    let r = run_into(&case_path("viscous-2pct"), &long);
    assert_eq!(r.status.code(), Some(0), "{}", stderr_of(&r));
    assert!(long.join("spec.json").is_file());
    let r = sh("\"$B\" run --backend cpu --quiet --out .");
    assert_eq!(r.status.code(), Some(2));
    assert!(
        stderr_of(&r).contains("current directory"),
        "{}",
        stderr_of(&r)
    );
    assert!(r.stdout.is_empty());
    let both = dir.path().join("both");
    let handles: Vec<_> = (0..2)
        .map(|_| {
            let b = both.clone();
            std::thread::spawn(move || run_into(&case_path("viscous-2pct"), &b))
        })
        .collect();
    for h in handles {
        let r = h.join().unwrap();
        assert_eq!(r.status.code(), Some(0), "{}", stderr_of(&r));
    }
    assert!(both.join("spec.json").is_file());
    let leftovers: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().contains("cabledamp-tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn a_killed_command_leaves_nothing_a_rerun_does_not_remove() {
    // Round 2, item 14: a killed charts, reproduce or simulate left its temporary directory
    // beside the output. The next run into the same directory removes it (the writer removes
    // the temporaries of processes that no longer run, for every command).
    let dir = tempfile::tempdir().unwrap();
    let result = dir.path().join("r");
    assert!(
        run_into(&case_path("lab-semiactive"), &result)
            .status
            .success()
    );
    let result = result.join("result.json");
    let out = dir.path().join("sim");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_cabledamp"))
        .args([
            "simulate",
            result.to_str().unwrap(),
            "--batch",
            "--amplitudes-m",
            "0.001,0.002,0.003,0.004",
            "--duration-s",
            "2500",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .spawn()
        .unwrap();
    let temp = || {
        fs::read_dir(dir.path())
            .unwrap()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().contains("cabledamp-tmp"))
            .count()
    };
    let start = std::time::Instant::now();
    while temp() == 0 && start.elapsed().as_secs() < 30 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(temp(), 1, "the killed run's temporary is there");
    let r = cabledamp(&[
        "simulate",
        result.to_str().unwrap(),
        "--duration-s",
        "0.5",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr_of(&r));
    assert_eq!(temp(), 0, "the rerun removed it");
    assert!(out.join("simulate.json").is_file());
}

#[test]
fn a_read_only_earlier_output_is_refused_before_anything_is_computed() {
    // Round 2, item 15: an earlier output the user made read-only was exchanged away, then
    // the command failed removing it. Now it is refused first, and left as it was. Root may
    // remove anything, so as root the command runs as `nobody` (setpriv), from a copy of the
    // binary in a directory `nobody` can reach.
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    fs::set_permissions(dir.path(), fs::Permissions::from_mode(0o777)).unwrap();
    let bin = dir.path().join("cabledamp");
    fs::copy(env!("CARGO_BIN_EXE_cabledamp"), &bin).unwrap();
    fs::set_permissions(&bin, fs::Permissions::from_mode(0o755)).unwrap();
    let root = unsafe { libc::geteuid() } == 0;
    let command = |args: &[&str]| {
        let mut c = if root {
            let mut c = std::process::Command::new("setpriv");
            c.args(["--reuid", "65534", "--regid", "65534", "--clear-groups"])
                .arg(&bin);
            c
        } else {
            std::process::Command::new(&bin)
        };
        c.args(args).current_dir(dir.path()).output().unwrap()
    };
    let first = command(&["run", "--backend", "cpu", "--quiet", "--out", "o"]);
    assert_eq!(first.status.code(), Some(0), "{}", stderr_of(&first));
    let out = dir.path().join("o");
    let before: Vec<_> = fs::read_dir(&out)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    fs::set_permissions(&out, fs::Permissions::from_mode(0o555)).unwrap();
    let r = command(&["run", "--backend", "cpu", "--quiet", "--out", "o"]);
    fs::set_permissions(&out, fs::Permissions::from_mode(0o755)).unwrap();
    assert_eq!(r.status.code(), Some(2), "{}", stderr_of(&r));
    assert!(stderr_of(&r).contains("not writable"), "{}", stderr_of(&r));
    assert!(r.stdout.is_empty());
    let after: Vec<_> = fs::read_dir(&out)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(before.len(), after.len());
    let leftovers = fs::read_dir(dir.path())
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().contains("cabledamp-tmp"))
        .count();
    assert_eq!(leftovers, 0);
}
