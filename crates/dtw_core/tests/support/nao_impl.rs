//! The NAO behavior recordings for tests and benches: `RPRAE_DATA`, or the
//! workspace's `../shared/datasets/prae_nao`.

use std::path::{Path, PathBuf};

use ndarray::Array2;

pub fn data_root() -> PathBuf {
    let root = std::env::var_os("RPRAE_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/datasets/prae_nao"));
    if root.join("target").is_dir() {
        root.join("target")
    } else {
        root
    }
}

/// All 432 behavior trajectories (T, 10), ordered by split, session and file.
pub fn behaviors() -> Vec<Array2<f64>> {
    let root = data_root();
    let mut files = Vec::new();
    for split in ["behavior_train", "behavior_test"] {
        let dir = root.join(split);
        let sessions = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("NAO data not found at {}: {e}; set RPRAE_DATA", dir.display()));
        for session in sessions {
            for f in std::fs::read_dir(session.unwrap().path()).unwrap() {
                files.push(f.unwrap().path());
            }
        }
    }
    files.sort();
    files.iter().map(|f| read(f)).collect()
}

fn read(path: &Path) -> Array2<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    let d = rows[0].len();
    Array2::from_shape_vec((rows.len(), d), rows.concat()).unwrap()
}
