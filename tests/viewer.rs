//! The report's viewer end to end: `scanwalk evaluate --report DIR` writes `index.html`
//! and everything it loads into DIR with relative paths only; the page then runs in
//! headless Chromium (tests/browser/check.mjs, playwright-core driving the system's
//! Chromium): the scene loads, the canvas is not blank, the walk advances, a click on a
//! finding flies the camera to its pin, no console error, no request outside the folder.
//! Without Chromium or the node packages the browser part skips with a message.

use std::path::{Path, PathBuf};
use std::process::Command;

use base64::Engine as _;

fn scanwalk(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_scanwalk")).args(args).output().expect("run");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn chromium() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("SCANWALK_CHROMIUM") {
        return Some(PathBuf::from(p)).filter(|p| p.is_file());
    }
    ["/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"]
        .into_iter()
        .map(PathBuf::from)
        .find(|p| p.is_file())
}

#[test]
fn the_report_folder_has_a_viewer_that_works_offline() {
    let dir = std::env::temp_dir().join(format!("scanwalk-viewer-{}", std::process::id()));
    let report = dir.join("report");
    let (code, _, err) = scanwalk(&[
        "evaluate",
        "--points",
        "600000",
        "--profile",
        "all",
        "--report",
        report.to_str().expect("path"),
    ]);
    assert_eq!(code, 0, "{err}");
    let page = report.join("index.html");
    assert!(err.contains(&format!("open {}", page.display())), "{err}");
    for file in ["index.html", "viewer.js", "report.js", "scene.js", "scene.glb"] {
        assert!(report.join(file).is_file(), "no {file}");
    }
    assert!(report.join("vendor/three/three-bundle.min.js").is_file());
    assert!(report.join("vendor/three/LICENSE").is_file());
    // The page loads only what is beside it.
    let html = std::fs::read_to_string(&page).expect("index.html");
    for src in html.split("src=\"").skip(1).filter_map(|s| s.split('"').next()) {
        assert!(!src.contains("//") && !src.starts_with('/'), "not a relative path: {src}");
        assert!(report.join(src).is_file(), "{src} is missing");
    }
    // scene.js holds exactly scene.glb.
    let js = std::fs::read_to_string(report.join("scene.js")).expect("scene.js");
    let b64 = js.split('"').nth(1).expect("base64 string");
    let bytes = base64::engine::general_purpose::STANDARD.decode(b64).expect("base64");
    assert_eq!(bytes, std::fs::read(report.join("scene.glb")).expect("scene.glb"));

    // Copy the folder elsewhere, as a reader would get it, and open the copy.
    let copy = dir.join("copied report");
    copy_dir(&report, &copy);
    std::fs::remove_dir_all(&report).expect("remove the original");
    browser_check(&copy);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn walk_writes_its_scene() {
    let dir = std::env::temp_dir().join(format!("scanwalk-walk-gltf-{}", std::process::id()));
    let glb = dir.join("walk.glb");
    let cloud = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/scans/indoor_room_lidar.pcd");
    let (code, _, err) = scanwalk(&[
        "walk",
        cloud.to_str().expect("path"),
        "--from=-1.0,1.5,-1.27",
        "--to=6.0,0.5,-1.27",
        "--gltf",
        glb.to_str().expect("path"),
    ]);
    assert_eq!(code, 0, "{err}");
    let bytes = std::fs::read(&glb).expect("walk.glb");
    assert_eq!(&bytes[0..4], b"glTF");
    let len = u32::from_le_bytes(bytes[12..16].try_into().expect("length")) as usize;
    let json: serde_json::Value = serde_json::from_slice(&bytes[20..20 + len]).expect("JSON");
    let names: Vec<&str> = json["nodes"]
        .as_array()
        .expect("nodes")
        .iter()
        .filter_map(|n| n["name"].as_str())
        .collect();
    for name in ["environment-walk", "evaluation-0-route", "evaluation-0-human-pelvis"] {
        assert!(names.contains(&name), "no {name} in {names:?}");
    }
    assert_eq!(json["animations"][0]["name"], "evaluation-0-walk");
    let _ = std::fs::remove_dir_all(&dir);
}

fn browser_check(folder: &Path) {
    let browser = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/browser");
    let Some(chromium) = chromium() else {
        eprintln!(
            "SKIP browser test: no Chromium (apt-get install chromium, or set SCANWALK_CHROMIUM)"
        );
        return;
    };
    if !browser.join("node_modules/playwright-core").is_dir() {
        eprintln!(
            "SKIP browser test: no tests/browser/node_modules (run `npm ci` in tests/browser)"
        );
        return;
    }
    let shots = Path::new(env!("CARGO_TARGET_TMPDIR")).join("viewer-screenshots");
    let out = match Command::new("node")
        .arg(browser.join("check.mjs"))
        .arg(folder)
        .arg(&shots)
        .arg(&chromium)
        .output()
    {
        Ok(out) => out,
        Err(e) => {
            eprintln!("SKIP browser test: node does not run ({e})");
            return;
        }
    };
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "the viewer failed in Chromium:\n{stdout}\n{stderr}");
    eprintln!("browser test passed; screenshots in {}", shots.display());
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("mkdir");
    for entry in std::fs::read_dir(from).expect("read_dir") {
        let path = entry.expect("entry").path();
        let target = to.join(path.file_name().expect("name"));
        if path.is_dir() {
            copy_dir(&path, &target);
        } else {
            std::fs::copy(&path, &target).expect("copy");
        }
    }
}
