//! `study` and `update`: every case of a study file run on the base model; the model's
//! parameters fitted to measured values.

use std::path::Path;

use whirl::Error;
use whirl::io::write::{write_all, write_atomic};
use whirl::output::svg as plot;
use whirl::study::{CaseResult, Study};

use super::args::count_arg;
use super::output::{print_json, print_out, to_json};
use crate::{StudyArgs, UpdateArgs};

pub fn study(a: StudyArgs) -> Result<(), Error> {
    let StudyArgs { base, study, out, jobs, json } = a;
    let jobs = count_arg("--jobs", jobs, 1, 256)?;
    let st = whirl::io::study_file::load(&base, &study)?;
    if let Some(dir) = &out {
        check_out_dir(dir)?;
    }
    let n = st.cases.len();
    eprintln!("running {n} cases");
    let progress = |d: usize, n: usize, name: &str| {
        let w = 30 * d / n;
        eprintln!("[{}{}] {d}/{n} {name}", "#".repeat(w), " ".repeat(30 - w));
    };
    let rs = whirl::study::run(&st, jobs, &progress);
    let summary = whirl::study::monte_carlo_summary(&st, &rs);
    let mut md = whirl::output::study::markdown(&rs);
    if let Some(s) = &summary {
        md += &whirl::output::study::monte_carlo_markdown(s, st.range.1);
    }
    if json {
        print_json(&serde_json::json!({ "base": base.display().to_string(), "study": study.display().to_string(), "cases": rs, "monte_carlo": summary }))?;
    } else {
        print_out(&md)?;
    }
    if let Some(dir) = out {
        write_files(&dir, &st, &rs, md)?;
    }
    Ok(())
}

/// The output folder exists and takes a file: a folder we cannot write to is found now, not
/// after the whole study has run.
fn check_out_dir(dir: &Path) -> Result<(), Error> {
    if !dir.is_dir() {
        return Err(Error::io(dir.to_path_buf(), std::io::ErrorKind::NotFound, "the output folder does not exist; create it first"));
    }
    write_atomic(&dir.join(".whirl-write-check"), "")
        .and_then(|_| std::fs::remove_file(dir.join(".whirl-write-check")).map_err(|e| Error::Io { path: dir.to_path_buf(), source: e }))
}

/// study.md (`md`), study.csv, study.json and, for a stability study, study.svg in `dir`.
fn write_files(dir: &Path, st: &Study, rs: &[CaseResult], md: String) -> Result<(), Error> {
    let mut files = vec![(dir.join("study.md"), md), (dir.join("study.csv"), whirl::output::study::csv(rs)), (dir.join("study.json"), to_json(&rs)?)];
    if st.analysis == whirl::study::Analysis::Stability {
        files.push((dir.join("study.svg"), plot::study_svg(rs, st.range.1)));
    }
    write_all(&files)?;
    eprintln!("wrote the study's files in {}", dir.display());
    Ok(())
}

pub fn update(a: UpdateArgs) -> Result<(), Error> {
    let problem = whirl::io::update_file::load(&a.model, &a.update)?;
    let r = whirl::update::update(&problem)?;
    super::output::emit(a.json, &a.model, problem.units, &r, || whirl::output::table::update_table(&r))?;
    if let (Some(out), whirl::update::Base::File { text: base_text, .. }) = (&a.out, &problem.base) {
        let head = format!("# {} updated by whirl update {} (chi2 = {:.4}; docs/model-format.md)\n", a.model.display(), a.update.display(), r.chi2);
        let text = match whirl::io::study_file::edited(base_text, &r.changes) {
            Some(t) => format!("{head}{t}"),
            None => {
                eprintln!("note: a change adds a key, so the updated model is written anew, without the base file's comments");
                format!("{head}{}", whirl::io::study_file::changed(&a.model, base_text, &r.changes)?.0)
            }
        };
        write_atomic(out, &text)?;
        eprintln!("wrote {}", out.display());
    }
    Ok(())
}
