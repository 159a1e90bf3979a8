//! `run` for a scenario of a vehicle with three or more axles: at its `distribution_pct`, on
//! each soil, the run to its outcome beside the joint steady state (`<scenario>_axles`) and
//! the time history (`<scenario>_history`), each with its plot.

use crate::engine::axles::{AxlesTrace, DistributionRow, run_axles_traces, run_distributions};
use crate::engine::vehicle::Method;
use crate::io::plot::{Panel, PlotSpec, Series};
use crate::io::scenario::Scenario;
use crate::io::tables::{axles_trace_table, distribution_table};

use super::commands::{Job, Writer};

/// Runs the outputs the scenario asks for and writes them with `w`.
pub(super) fn run(
    job: &Job,
    w: &Writer<'_>,
    pool: &rayon::ThreadPool,
    sweep_wanted: bool,
    history_wanted: bool,
) -> anyhow::Result<()> {
    let s = &job.scenario;
    let cases = pool.install(|| job.axles_cases())?;
    if sweep_wanted {
        let rows = pool.install(|| run_distributions(&cases, &()))?;
        w.write(
            "axles",
            &distribution_table(&rows),
            &distribution_plot(s, &rows),
        )?;
        for r in &rows {
            let power = r.values.as_ref().map_or_else(
                || "no operating point".to_owned(),
                |v| format!("{:.3} kW", v.power_kw),
            );
            outln!(
                "  {} {} at {}: {}, {power}",
                r.soil,
                r.method.as_str(),
                r.distribution,
                r.status
            );
        }
    }
    if history_wanted {
        let traces = pool.install(|| run_axles_traces(&cases, &()))?;
        w.write(
            "history",
            &axles_trace_table(&traces),
            &trace_plot(s, &traces),
        )?;
        for t in &traces {
            outln!(
                "  {} at {}: {} samples, {}",
                t.soil,
                t.distribution,
                t.samples.len(),
                t.status.as_str()
            );
        }
    }
    Ok(())
}

/// Slip, wheel load and drawbar pull against the axle number, a series per soil and method.
fn distribution_plot(s: &Scenario, rows: &[DistributionRow]) -> PlotSpec {
    type Of = fn(&crate::engine::axles::AxleValues) -> f64;
    let quantities: [(&str, &str, Of); 3] = [
        ("(a) slip", "slip [-]", |a| a.slip),
        ("(b) wheel load", "wheel load [kN]", |a| a.load_n / 1e3),
        ("(c) drawbar pull", "drawbar pull per wheel [kN]", |a| {
            a.drawbar_pull_n / 1e3
        }),
    ];
    let panels = quantities
        .iter()
        .map(|&(title, y_label, of)| Panel {
            title: title.into(),
            x_label: "axle (1 = front)".into(),
            y_label: y_label.into(),
            series: rows
                .iter()
                .filter_map(|r| {
                    let v = r.values.as_ref()?;
                    Some(Series {
                        label: format!("{} {}", r.soil, r.method.as_str()),
                        points: v
                            .axles
                            .iter()
                            .enumerate()
                            .map(|(k, a)| ((k + 1) as f64, of(a)))
                            .collect(),
                        markers: true,
                        line: r.method == Method::SteadyState,
                    })
                })
                .collect(),
        })
        .collect();
    PlotSpec {
        title: format!("{}: {}", s.name, s.params.description),
        rows: 1,
        cols: 3,
        panels,
    }
}

/// Speed and axle torques against time, one row of panels per soil.
fn trace_plot(s: &Scenario, traces: &[AxlesTrace]) -> PlotSpec {
    let mut panels = Vec::new();
    for t in traces {
        panels.push(Panel {
            title: format!("(a) {}", t.soil),
            x_label: "time [s]".into(),
            y_label: "speed [km/h]".into(),
            series: vec![Series {
                label: t.distribution.to_string(),
                points: t.samples.iter().map(|p| (p.t_s, p.speed_kmh)).collect(),
                markers: false,
                line: true,
            }],
        });
        panels.push(Panel {
            title: format!("(b) {}", t.soil),
            x_label: "time [s]".into(),
            y_label: "axle torque [kN m]".into(),
            series: (0..t.distribution.len())
                .map(|k| Series {
                    label: format!("axle {}", k + 1),
                    points: t
                        .samples
                        .iter()
                        .map(|p| (p.t_s, p.axles[k].torque_nm / 1e3))
                        .collect(),
                    markers: false,
                    line: true,
                })
                .collect(),
        });
    }
    PlotSpec {
        title: format!("{}: {}", s.name, s.params.description),
        rows: traces.len().max(1),
        cols: 2,
        panels,
    }
}
