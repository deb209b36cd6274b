//! A study's results as Markdown and CSV tables.

use crate::study::CaseResult;

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}")).unwrap_or_else(|| "-".into())
}

/// The study as a Markdown table.
pub fn markdown(rs: &[CaseResult]) -> String {
    if rs.iter().any(|r| r.free_free_hz.is_some()) {
        let mut o = String::from("| case | first free-free mode (Hz) | ζ | log dec |\n|---|---|---|---|\n");
        for r in rs {
            let ld = r.free_free_damping_ratio.map(crate::analysis::modes::log_dec);
            o += &format!("| {} | {} | {} | {} |\n", r.name, opt(r.free_free_hz, 1), opt(r.free_free_damping_ratio, 4), opt(ld, 4));
        }
        return o;
    }
    let mut o = String::from("| case | first critical (rpm) | threshold (rpm) | unstable mode (cpm) | whirl | vs baseline |\n|---|---|---|---|---|---|\n");
    for r in rs {
        o += &format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            r.name,
            opt(r.first_critical_rpm, 0),
            opt(r.threshold_rpm, 0),
            opt(r.frequency_cpm, 0),
            r.whirl.map(|w| w.as_str()).unwrap_or("-"),
            r.error.as_deref().map(|e| format!("error: {e}")).unwrap_or_else(|| r.trend.clone())
        );
    }
    o
}

/// The study as CSV, one row per case.
pub fn csv(rs: &[CaseResult]) -> String {
    let q = |s: &str| format!("\"{}\"", s.replace('"', "\"\""));
    let mut o = String::from("case,first_critical_rpm,threshold_rpm,frequency_cpm,free_free_hz,free_free_damping_ratio,whirl,trend,error,note\n");
    let num = |v: Option<f64>, d: usize| v.map(|x| format!("{x:.d$}")).unwrap_or_default();
    for r in rs {
        o += &format!(
            "{},{},{},{},{},{},{},{},{},{}\n",
            q(&r.name),
            num(r.first_critical_rpm, 1),
            num(r.threshold_rpm, 1),
            num(r.frequency_cpm, 1),
            num(r.free_free_hz, 2),
            num(r.free_free_damping_ratio, 5),
            r.whirl.map(|w| w.as_str()).unwrap_or(""),
            q(&r.trend),
            q(r.error.as_deref().unwrap_or("")),
            q(&r.note)
        );
    }
    o
}

/// A Monte Carlo study's summary as Markdown: the threshold's percentiles (above the range for a
/// stable sample), the fraction unstable within the range, the parameters' rank correlations.
pub fn monte_carlo_markdown(s: &crate::study::MonteCarloSummary, range_hi: f64) -> String {
    let mut o = format!("\n{} samples (seed {}), {} failed\n\n| threshold percentile | rpm |\n|---|---|\n", s.samples, s.seed, s.failed);
    for (p, v) in &s.threshold_percentiles_rpm {
        o += &format!("| {p:.0} % | {} |\n", v.map(|x| format!("{x:.0}")).unwrap_or_else(|| format!("> {range_hi:.0} (stable)")));
    }
    o += &format!(
        "\nunstable below {range_hi:.0} rpm: {:.1} % of the samples\n\n| parameter | Spearman ρ with the threshold |\n|---|---|\n",
        100.0 * s.probability_unstable
    );
    for (p, r) in &s.influence {
        o += &format!("| {p} | {} |\n", r.map(|x| format!("{x:+.3}")).unwrap_or_else(|| "-".into()));
    }
    o
}
