//! `rollaxis example N`: the paper's worked examples, each solved from its inputs on a base design
//! (`--design`, default the embedded Table 1 / Example I), reported like the paper's Table 3 with
//! modes and check, and the spectrum overlays of the paper's figures written into an output
//! directory.
//!
//! A new example is one more entry in [`EXAMPLES`]: a function from the base design to what it
//! solved, the designs it analyses and the figures it draws.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::analysis::frf::FrfSettings;
use crate::design::numeric::{FrameCondition, Solution};
use crate::design::parameters::{GammaDesign, MountSet};
use crate::design::presets::{self, Preset};
use crate::design::solver::{self, Solved};
use crate::design_file::Design;

use super::ReportError;
use super::align::{self, AlignedReport};
use super::check::{self, CheckReport};
use super::frf::{self, DesignSpectrum, FrfReport, Plot};
use super::loaded::{self, Loaded};
use super::modes::{self, ModesReport};
use super::saved_design;
use super::solution::{self, SolutionReport, SolvedBy};
use crate::output::atomic;

mod iv;
mod layouts;

pub use iv::OtherReading;
use layouts::Layout;
pub use layouts::LayoutReport;

pub struct Example {
    pub number: u32,
    pub title: &'static str,
    /// Whether the no-argument tour runs it.
    pub in_tour: bool,
    pub run: fn(&Loaded, &Inputs) -> Result<Worked, ReportError>,
}

/// What an example takes besides the base design.
pub struct Inputs<'a> {
    /// Section 7 alternatives (example 2).
    pub variants: &'a [Variant],
    /// The reading of the frame condition (31a–e) Example IV solves and draws first.
    pub frame: FrameCondition,
}

pub const EXAMPLES: &[Example] = &[
    Example {
        number: 1,
        title: "Example I: the coupled system with arbitrary mount placement (Section 5.1)",
        in_tour: true,
        run: example_1,
    },
    Example {
        number: 2,
        title: "Example II: powertrain mounts from condition (i) only (Section 5.2)",
        in_tour: true,
        run: example_2,
    },
    Example {
        number: 3,
        title: "Example III: powertrain mounts from the least squares of conditions (i) and (ii) \
                (Section 5.3)",
        in_tour: false,
        run: example_3,
    },
    Example {
        number: 4,
        title: "Example IV: frame mounts from the decoupled frame, with and without the aligned \
                frame TRA (Section 6)",
        in_tour: false,
        run: iv::example_4,
    },
];

/// The alternatives of Section 7 (Fig. 11), applied to the Example II design.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// μ1 and μ2 four times as large (4C).
    Damping4,
    /// Frame mounts ten times as stiff (10 K''_bi).
    FrameStiff10,
}

impl Variant {
    pub fn name(self) -> &'static str {
        match self {
            Variant::Damping4 => "damping4",
            Variant::FrameStiff10 => "frame-stiff10",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Variant::Damping4 => "Example II with 4C",
            Variant::FrameStiff10 => "Example II with 10 K''_bi",
        }
    }

    pub fn apply(self, design: &GammaDesign) -> GammaDesign {
        match self {
            Variant::Damping4 => presets::with_damping_scaled(design, 4.0),
            Variant::FrameStiff10 => presets::with_frame_stiffness_scaled(design, 10.0),
        }
    }
}

/// What an example computed, before anything is written.
pub struct Worked {
    /// Every design it analyses; figures and CSV files refer to them by index.
    designs: Vec<Loaded>,
    /// The example's own designs: their spectrum is written as CSV under this file name.
    csv: Vec<(usize, String)>,
    figures: Vec<Figure>,
    /// The example's solve (II, III, IV with the frame TRA not aligned); empty for Example I.
    solutions: Vec<SolutionReport>,
    solved_by: SolvedBy,
    solved_set: MountSet,
    aligned: Option<AlignedReport>,
    /// Example IV: the other reading of (31a–e).
    other_reading: Option<OtherReading>,
    /// Example IV: every layout of both readings, for the side-by-side table.
    layouts: Vec<Layout>,
    /// What an example could not compute besides its own solve (Example IV's coupled-roll layouts).
    notes: Vec<String>,
    /// Example I's layout table (nothing is solved there).
    layout: Option<String>,
    /// Every solved layout, for --save-designs: file stem and design.
    saved: Vec<(String, Design)>,
}

/// One entry per root, `<stem>_root<k>` (k = 0 the lowest), named `<label>, root <k>`.
pub(super) fn saved_layouts(
    stem: &str,
    label: &str,
    solutions: &[Solution],
) -> Vec<(String, Design)> {
    solutions
        .iter()
        .enumerate()
        .map(|(k, s)| {
            (
                format!("{stem}_root{k}"),
                saved_design::root_design(label, k, &s.design),
            )
        })
        .collect()
}

struct Figure {
    file: String,
    paper_figure: &'static str,
    designs: Vec<usize>,
}

/// Example I analyses the base design as it is: the paper's baseline when the base is the
/// embedded default.
fn example_1(base: &Loaded, _: &Inputs) -> Result<Worked, ReportError> {
    let design = Design {
        name: base.design.name.clone(),
        system: base.design.system.clone(),
    };
    Ok(Worked {
        designs: vec![loaded::assemble(design, base.origin.clone())?],
        csv: vec![(0, "example1_frf.csv".into())],
        figures: vec![Figure {
            file: "example1_frf.png".into(),
            paper_figure: "Fig. 4, Example I alone",
            designs: vec![0],
        }],
        solutions: Vec::new(),
        solved_by: SolvedBy::default(),
        solved_set: MountSet::Powertrain,
        aligned: None,
        other_reading: None,
        layouts: Vec::new(),
        notes: Vec::new(),
        layout: Some(solution::layout_table(
            &base.gamma_design()?,
            MountSet::Powertrain,
        )),
        saved: Vec::new(),
    })
}

/// Solves a preset kernel first, every kernel answer cross-checked by the numeric solver;
/// `what` names it in errors.
fn solve(what: &str, preset: &Preset) -> Result<Solved, ReportError> {
    solver::solve(&preset.design, &preset.selection, true).map_err(|source| ReportError::Solve {
        what: what.to_string(),
        source,
    })
}

fn reports(
    origin: &str,
    preset: &Preset,
    solutions: &[Solution],
) -> Result<Vec<SolutionReport>, ReportError> {
    solutions
        .iter()
        .map(|s| solution::report(origin, &preset.selection, s, None))
        .collect()
}

/// The lowest root's design: what the presets show first and draw.
fn lowest(solutions: &[Solution]) -> &GammaDesign {
    &solutions[0].design
}

fn origin(label: &str, base: &Loaded) -> String {
    format!("{label} solved on {}", base.origin)
}

/// Example II with every root, as Examples III (Fig. 5) and IV build on its lowest.
fn solved_example_ii(base: &Loaded) -> Result<(Preset, Solved), ReportError> {
    presets::solved_example_ii_on(&base.gamma_design()?).map_err(|source| ReportError::Solve {
        what: origin("Example II", base),
        source,
    })
}

fn example_2(base: &Loaded, inputs: &Inputs) -> Result<Worked, ReportError> {
    let variants = inputs.variants;
    let (preset, solved) = solved_example_ii(base)?;
    let ii_origin = origin("Example II", base);
    let ii = lowest(&solved.solutions);
    let mut designs = vec![
        loaded::assemble(base.design.clone(), base.origin.clone())?,
        loaded::from_gamma("Example II", ii, ii_origin.clone())?,
    ];
    let mut figures = vec![Figure {
        file: "example2_fig4.png".into(),
        paper_figure: "Fig. 4",
        designs: vec![0, 1],
    }];
    let mut csv = vec![(1, "example2_frf.csv".to_string())];
    if !variants.is_empty() {
        let mut shown = vec![1];
        for v in variants {
            let label = v.label();
            designs.push(loaded::from_gamma(
                label,
                &v.apply(ii),
                format!("{label}, {ii_origin}"),
            )?);
            shown.push(designs.len() - 1);
            csv.push((designs.len() - 1, format!("example2_{}_frf.csv", v.name())));
        }
        figures.push(Figure {
            file: "example2_fig11.png".into(),
            paper_figure: "Fig. 11",
            designs: shown,
        });
    }
    Ok(Worked {
        designs,
        csv,
        figures,
        solutions: reports(&ii_origin, &preset, &solved.solutions)?,
        solved_by: SolvedBy::of(&solved),
        solved_set: MountSet::Powertrain,
        aligned: None,
        other_reading: None,
        layouts: Vec::new(),
        notes: Vec::new(),
        layout: None,
        saved: saved_layouts("example2", "Example II", &solved.solutions),
    })
}

fn example_3(base: &Loaded, _: &Inputs) -> Result<Worked, ReportError> {
    let (_, ii) = solved_example_ii(base)?;
    let preset = presets::example_iii_on(&base.gamma_design()?);
    let iii_origin = origin("Example III", base);
    let solved = solve(&iii_origin, &preset)?;
    Ok(Worked {
        designs: vec![
            loaded::from_gamma(
                "Example II",
                lowest(&ii.solutions),
                origin("Example II", base),
            )?,
            loaded::from_gamma("Example III", lowest(&solved.solutions), iii_origin.clone())?,
        ],
        csv: vec![(1, "example3_frf.csv".into())],
        figures: vec![Figure {
            file: "example3_fig5.png".into(),
            paper_figure: "Fig. 5",
            designs: vec![0, 1],
        }],
        solutions: reports(&iii_origin, &preset, &solved.solutions)?,
        solved_by: SolvedBy::of(&solved),
        solved_set: MountSet::Powertrain,
        aligned: None,
        other_reading: None,
        layouts: Vec::new(),
        notes: Vec::new(),
        layout: None,
        saved: saved_layouts("example3", "Example III", &solved.solutions),
    })
}

/// The README's contract: `example`, `solutions` (ascending by omega_hz), plus what the example
/// analysed and wrote.
#[derive(Debug, Serialize)]
pub struct ExampleReport {
    pub example: u32,
    pub title: &'static str,
    pub variants: Vec<&'static str>,
    /// The example's own solve: the powertrain mounts (II, III) or the frame mounts (IV, frame TRA
    /// not aligned); empty for Example I.
    pub solutions: Vec<SolutionReport>,
    /// Which path solved `solutions` (null for Example I).
    #[serde(flatten)]
    pub solved_by: SolvedBy,
    /// Example IV with the aligned frame inertia: the alignment and its frame-mount solve.
    pub aligned: Option<AlignedReport>,
    /// Example IV: the reading of (31a–e) of `solutions` and `aligned` (null otherwise).
    pub frame_condition: Option<&'static str>,
    /// Example IV: the other reading, solved the same way.
    pub other_reading: Option<OtherReading>,
    /// Example IV: Example II and every layout of both readings side by side (empty otherwise).
    pub layouts: Vec<LayoutReport>,
    /// Layouts that could not be computed, and why.
    pub notes: Vec<String>,
    pub designs: Vec<DesignReport>,
    pub figures: Vec<FigureReport>,
    pub frf: FrfReport,
    /// The design files written by --save-designs (empty without it).
    pub saved_designs: Vec<PathBuf>,
    #[serde(skip)]
    text: Text,
}

/// What only the tables need.
#[derive(Debug, Default)]
struct Text {
    solved_set: Option<MountSet>,
    layout: Option<String>,
    /// Indices into `designs` of the example's own designs (modes and check are printed for them).
    own: Vec<usize>,
}

#[derive(Debug, Serialize)]
pub struct DesignReport {
    pub modes: ModesReport,
    pub check: CheckReport,
}

#[derive(Debug, Serialize)]
pub struct FigureReport {
    pub paper_figure: &'static str,
    pub file: PathBuf,
    /// The designs drawn, by name.
    pub designs: Vec<String>,
}

/// A directory this run created: removed again (it is still empty then) when the run fails
/// before its files are written, so a refused run leaves nothing behind.
struct NewDir(Option<PathBuf>);

impl NewDir {
    fn keep(mut self) {
        self.0 = None;
    }
}

impl Drop for NewDir {
    fn drop(&mut self) {
        if let Some(dir) = &self.0 {
            let _ = std::fs::remove_dir(dir);
        }
    }
}

/// An output directory (`--out-dir`, `--save-designs`) is created (one level: its parent must
/// exist, as for any output path) once everything is computed.
fn prepare_out_dir(flag: &'static str, out_dir: &Path) -> Result<NewDir, ReportError> {
    let refuse = |reason: String| ReportError::Flag {
        flag,
        reason: format!("{}: {reason}", out_dir.display()),
    };
    match std::fs::metadata(out_dir) {
        Ok(m) if m.is_dir() => Ok(NewDir(None)),
        Ok(_) => Err(refuse(
            "exists and is not a directory; name a directory for the files".to_string(),
        )),
        Err(_) => match std::fs::create_dir(out_dir) {
            Ok(()) => Ok(NewDir(Some(out_dir.to_path_buf()))),
            Err(e) => Err(refuse(match e.kind() {
                std::io::ErrorKind::NotFound => {
                    "its parent directory does not exist (create it first)".to_string()
                }
                _ => format!("cannot create the directory: {e}"),
            })),
        },
    }
}

/// Example `number`, refused when it has no such example or when `variants` or
/// `frame_condition` do not belong to it.
pub fn find(
    number: u32,
    variants: &[Variant],
    frame_condition: Option<FrameCondition>,
) -> Result<&'static Example, ReportError> {
    let Some(example) = EXAMPLES.iter().find(|e| e.number == number) else {
        return Err(ReportError::Flag {
            flag: "example",
            reason: format!("there is no example {number}"),
        });
    };
    if !variants.is_empty() && number != 2 {
        return Err(ReportError::Flag {
            flag: "--variant",
            reason: format!(
                "example {number} has no variants; the Section 7 alternatives (Fig. 11) belong \
                 to example 2"
            ),
        });
    }
    if frame_condition.is_some() && number != 4 {
        return Err(ReportError::Flag {
            flag: "--frame-condition",
            reason: format!(
                "example {number} solves no frame mounts; the frame condition (31a–e) belongs to \
                 example 4"
            ),
        });
    }
    Ok(example)
}

/// Computes everything first and writes the files last, so a failure leaves no output behind.
pub fn run(
    example: &Example,
    base: &Loaded,
    out_dir: &Path,
    variants: &[Variant],
    frame_condition: Option<FrameCondition>,
    settings: &FrfSettings,
    save_designs: Option<&Path>,
) -> Result<ExampleReport, ReportError> {
    let (number, settings) = (example.number, *settings);
    let inputs = Inputs {
        variants,
        frame: frame_condition.unwrap_or_default(),
    };
    let worked = (example.run)(base, &inputs)?;
    let mut reports = Vec::with_capacity(worked.designs.len());
    let mut spectra = Vec::with_capacity(worked.designs.len());
    for d in &worked.designs {
        reports.push(DesignReport {
            modes: modes::report(d)?,
            check: check::report(d)?,
        });
        spectra.push(frf::compute(d, &settings)?);
    }
    let csv_paths: Vec<(usize, PathBuf)> = worked
        .csv
        .iter()
        .map(|(i, name)| (*i, out_dir.join(name)))
        .collect();
    let csvs: Vec<(&DesignSpectrum, &Path)> = csv_paths
        .iter()
        .map(|(i, p)| (&spectra[*i], p.as_path()))
        .collect();
    let figure_spectra: Vec<Vec<&DesignSpectrum>> = worked
        .figures
        .iter()
        .map(|f| f.designs.iter().map(|i| &spectra[*i]).collect())
        .collect();
    let figure_paths: Vec<PathBuf> = worked
        .figures
        .iter()
        .map(|f| out_dir.join(&f.file))
        .collect();
    let plots: Vec<Plot<'_>> = figure_spectra
        .iter()
        .zip(&figure_paths)
        .zip(&worked.figures)
        .map(|((spectra, path), f)| Plot {
            spectra,
            path,
            caption: Some(f.paper_figure),
        })
        .collect();
    let layouts =
        if worked.layouts.is_empty() {
            Vec::new()
        } else {
            std::iter::once(layouts::report(&worked.designs[1], &spectra[1], None))
                .chain(worked.layouts.iter().map(|l| {
                    layouts::report(&worked.designs[l.design], &spectra[l.design], Some(l))
                }))
                .collect::<Result<Vec<_>, _>>()?
        };
    let new_out_dir = prepare_out_dir("--out-dir", out_dir)?;
    let (new_designs_dir, staged_designs) = match save_designs {
        Some(dir) => {
            let new_dir = prepare_out_dir("--save-designs", dir)?;
            let staged = worked
                .saved
                .iter()
                .map(|(stem, design)| {
                    saved_design::stage(&dir.join(format!("{stem}.toml")), design, &base.origin)
                })
                .collect::<Result<Vec<_>, _>>()?;
            (new_dir, staged)
        }
        None => (NewDir(None), Vec::new()),
    };
    let written = frf::write_files(&csvs, &plots, &settings)?;
    let saved_designs = atomic::commit_all(staged_designs)?;
    new_out_dir.keep();
    new_designs_dir.keep();
    let figures = worked
        .figures
        .iter()
        .zip(figure_paths)
        .map(|(f, file)| FigureReport {
            paper_figure: f.paper_figure,
            file,
            designs: f
                .designs
                .iter()
                .map(|i| worked.designs[*i].design.name.clone())
                .collect(),
        })
        .collect();
    Ok(ExampleReport {
        example: number,
        title: example.title,
        variants: variants.iter().map(|v| v.name()).collect(),
        solutions: worked.solutions,
        solved_by: worked.solved_by,
        aligned: worked.aligned,
        frame_condition: (number == 4).then(|| inputs.frame.name()),
        other_reading: worked.other_reading,
        layouts,
        notes: worked.notes,
        designs: reports,
        figures,
        frf: FrfReport {
            settings: frf::settings_report(&settings),
            designs: spectra.iter().map(frf::peaks).collect(),
            written,
        },
        saved_designs,
        text: Text {
            solved_set: (number != 1).then_some(worked.solved_set),
            layout: worked.layout,
            own: worked.csv.iter().map(|(i, _)| *i).collect(),
        },
    })
}

pub fn render(r: &ExampleReport) -> String {
    let mut out = format!("== {}\n\n", r.title);
    if let Some(layout) = &r.text.layout {
        out.push_str("Mount locations (γ = 1 in Γ_TRA is the reference layout, Eq. 25)\n");
        out.push_str(layout);
        out.push('\n');
    }
    if let Some(set) = r.text.solved_set {
        let mounts = match set {
            MountSet::Powertrain => "powertrain",
            MountSet::Frame => "frame",
        };
        let heading = if r.aligned.is_some() {
            " (frame TRA not aligned)"
        } else {
            ""
        };
        out.push_str(&format!(
            "Solved {mounts} mount locations{heading}, every real root ascending; the lowest is \
             drawn\n"
        ));
        out.push_str(&r.solved_by.render());
        out.push_str(&solution::render(&r.solutions, set));
        if let Some(a) = &r.aligned {
            out.push_str("Frame TRA alignment (Section 6.1, B7–B9)\n");
            out.push_str(&align::render(&a.alignment));
            out.push_str("\nSolved frame mount locations with the aligned frame inertia\n");
            out.push_str(&a.solved_by.render());
            out.push_str(&solution::render(&a.solutions, set));
        }
        if let Some(o) = &r.other_reading {
            out.push_str(&format!(
                "\nThe {} frame condition, solved the same way (TRA not aligned)\n",
                o.frame_condition
            ));
            out.push_str(&o.solved_by.render());
            out.push_str(&solution::render(&o.solutions, set));
            out.push_str("With the aligned frame inertia\n");
            out.push_str(&o.aligned_solved_by.render());
            out.push_str(&solution::render(&o.aligned_solutions, set));
        }
        if !r.layouts.is_empty() {
            out.push_str(&layouts::render(&r.layouts));
        }
        for note in &r.notes {
            out.push_str(&format!("not computed: {note}\n"));
        }
    }
    for i in &r.text.own {
        if let Some(d) = r.designs.get(*i) {
            out.push_str(&modes::render(&d.modes));
            out.push_str(&check::render(&d.check));
            out.push('\n');
        }
    }
    for f in &r.figures {
        out.push_str(&format!(
            "{} ({}): {}\n",
            f.paper_figure,
            f.designs.join(" vs "),
            f.file.display()
        ));
    }
    out.push_str(&frf::render(&r.frf));
    for path in &r.saved_designs {
        out.push_str(&format!("wrote {}\n", path.display()));
    }
    out
}
