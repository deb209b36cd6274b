//! `whirl report`: one self-contained HTML page (inline SVG, no scripts, links, fonts or
//! network), every section present, and — where Chromium is installed (CI installs it and sets
//! WHIRL_REQUIRE_CHROMIUM=1, so there it must be) — rendered headless without errors.
mod common;

use std::process::Command;

#[test]
fn report_is_self_contained_and_renders_in_chromium() {
    let scratch = common::Scratch::new("report");
    let dir = scratch.path();
    let model = common::root().join("examples/jafri/single_disk_loose.toml");
    let fit = common::root().join("examples/fit/single_disk_loose.toml");
    let report = ["report", model.to_str().unwrap(), "--out", dir.to_str().unwrap(), "--speeds", "0:15000:250", "--fit", fit.to_str().unwrap()];
    let out = common::whirl(&report);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    for id in ["model", "campbell", "stability", "critical-map", "response", "fit", "warnings"] {
        assert!(page.contains(&format!("<section id=\"{id}\">")), "section {id}");
    }
    assert!(page.matches("<svg").count() >= 6, "inline plots");
    for external in ["<script", "<link", "<img", "url(", "@font-face", "@import", "https://", "src="] {
        assert!(!page.contains(external), "self-contained: found {external}");
    }
    assert!(!page.contains("NaN") && !page.contains("inf "), "no NaN or infinity printed");

    // a friction model still gets its report, the linear sections saying why they are missing
    let coulomb = common::root().join("examples/friction/coulomb_tilting_disk.toml");
    let out = common::whirl(&["report", coulomb.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    assert!(std::fs::read_to_string(dir.join("report.html")).unwrap().contains("Not available for this model"));
    // put the first report back for the browser
    let out = common::whirl(&report);
    assert!(out.status.success());

    let chromium = ["/usr/bin/chromium", "/usr/bin/chromium-browser"].into_iter().find(|p| std::path::Path::new(p).exists());
    let Some(chromium) = chromium else {
        assert!(std::env::var_os("WHIRL_REQUIRE_CHROMIUM").is_none(), "WHIRL_REQUIRE_CHROMIUM is set but Chromium is not installed");
        eprintln!("Chromium not installed: the report was checked as text only");
        return;
    };
    let profile = dir.join("chromium-profile");
    let shot = dir.join("report.png");
    let flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
        "--window-size=1200,1800",
    ];
    let url = format!("file://{}", dir.join("report.html").display());
    let out = Command::new(chromium)
        .args(flags)
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--enable-logging=stderr")
        .arg("--dump-dom")
        .arg(&url)
        .output()
        .unwrap();
    assert!(out.status.success(), "chromium: {}", common::stderr(&out));
    let dom = common::stdout(&out);
    assert!(dom.contains("<section id=\"warnings\">") && dom.contains("Interference fit versus speed"), "the page loaded whole");
    let log = common::stderr(&out);
    for bad in ["ERROR:CONSOLE", "Uncaught", "Failed to load resource", "net::ERR_"] {
        assert!(!log.contains(bad), "chromium reported {bad}: {log}");
    }
    let out = Command::new(chromium)
        .args(flags)
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--screenshot={}", shot.display()))
        .arg(&url)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", common::stderr(&out));
    assert!(std::fs::metadata(&shot).unwrap().len() > 10_000, "a screenshot with something on it");
}
