//! `generated/DERIVATION.md`: every derived equation in readable form next to the paper's
//! printed form with a verdict, the proof steps of the singular-P theorem as computed, the
//! ranks and null spaces found, and the kernels with their operation counts.

use std::fmt::Write;

use symbolica::prelude::*;

use crate::artefact::{AffineKernel, LeastSquaresKernel, RefusedSelection, TemplateSelection};
use crate::codegen::alignment::AlignmentKernel;
use crate::compare::{self, Comparison, Verdict};
use crate::compatibility::substitute;
use crate::conditions::{condition_i, condition_ii, in_mounting_plane};
use crate::least_squares::LeastSquares;
use crate::linalg::{at_rational_point, generic_rank, jacobian, null_space};
use crate::model::Mount;
use crate::problem::{self, coupling_column_row1};
use crate::specialise::identical_mounts_in_gamma;
use crate::symbols::{Body, MountSet, display, display_as_is, var};
use crate::theorem::Proof;

fn code(e: &Atom) -> String {
    format!("`{}`", display(e))
}

/// Per-mount form of a row derived for a single mount 1: the mount term written with index i
/// under the sum, the λ terms outside it.
fn per_mount(e: &Atom) -> String {
    let lambda = var(crate::symbols::LAMBDA);
    let elastic = e.replace(lambda.clone()).with(Atom::num(0)).expand();
    let inertial = (e - &elastic).expand();
    let sum = format!("Σ_i [{}]", display(&elastic).replace("_m1", "_mi"));
    if inertial.is_zero() {
        format!("`{sum}`")
    } else {
        let rest = display(&inertial);
        let sep = if rest.starts_with('-') { " " } else { " + " };
        format!("`{sum}{sep}{rest}`")
    }
}

fn verdict_cell(v: &Verdict) -> String {
    match v {
        Verdict::Identical => "identical".into(),
        Verdict::SameUpToFactor(f) => format!("same equation: derived = {} × printed", code(f)),
        Verdict::Differs { factor, difference } => format!(
            "**differs**: derived − {} × printed = {}",
            code(factor),
            code(difference)
        ),
    }
}

fn table(out: &mut String, rows: &[Comparison]) {
    out.push_str("| equation | verdict |\n|---|---|\n");
    for c in rows {
        let _ = writeln!(out, "| {} | {} |", c.equation, verdict_cell(&c.verdict));
    }
    out.push('\n');
}

fn section_conditions(out: &mut String) {
    out.push_str("## 1. Conditions (i) and (ii) from the block formulas\n\n");
    out.push_str(
        "Per mount i: a symmetric, fully populated K_mi (k_xx … k_yz), r_g1,mi, and r_g2,mi. \
         E of Eq. (8), the block [[K, K E], [(K E)^T, E^T K E]] of Eq. (9) and the transposed \
         coupling block of Eq. (14) are multiplied by q_TRA = e4 and summed over the mounts. \
         Rows as residuals (left side minus right side); each row is a sum over the mounts of \
         the per-mount term shown.\n\n",
    );
    let one = Mount::symbolic_set(MountSet::Powertrain, 1);
    let ci = condition_i(&one, Body::Powertrain);
    let cii = condition_ii(&one);
    let labels = ["(17a)", "(17b)", "(17c)", "(17d)", "(17e)", "(17f)"];
    out.push_str("| row | derived residual of K_g1 q_TRA − λ M_g1 q_TRA |\n|---|---|\n");
    for (l, e) in labels.iter().zip(&ci) {
        let _ = writeln!(out, "| {l} | {} |", per_mount(e));
    }
    out.push_str("\n| row | derived K_g2,g1 q_TRA (before Eq. 20) |\n|---|---|\n");
    for (k, e) in cii.iter().enumerate() {
        let label = if k < 3 {
            format!("row {}", k + 1)
        } else {
            format!("(18{})", ["a", "b", "c"][k - 3])
        };
        let _ = writeln!(out, "| {label} | {} |", per_mount(e));
    }
    out.push_str("\nComparison with the print (N = 4, fully populated K_mi):\n\n");
    table(out, &compare::general_conditions(4));
}

fn section_theorem(out: &mut String, proof: &Proof) {
    out.push_str("## 2. Compatibility (20) and the singular-P theorem (Section 4.2)\n\n");
    out.push_str(
        "Substituting r_g2,mi = r_g1,mi − r_g1,g2 into condition (ii) and reading P off rows 4–6 \
         as P_jk = −∂(row 3+j)/∂r^k_g1,g2 gives, for N = 4 fully populated mounts:\n\n",
    );
    let names = ["P1", "P2", "P3"];
    let one = Mount::symbolic_set(MountSet::Powertrain, 1);
    let p_one = substitute(&condition_ii(&one), &one).p;
    for (n, e) in names.iter().zip(&p_one) {
        let _ = writeln!(out, "- {n} = {}", per_mount(e));
    }
    out.push_str("\nProof steps, each computed:\n\n");
    for statement in proof.statements() {
        let _ = writeln!(out, "- {statement}: holds (expands to zero)");
    }
    out.push_str(
        "\nWith P = 0, (23b) reads 0 = λ M_θ,g1 e1; its first row is λ e1^T M_θ,g1 e1 = λ I_x1 \
         with I_x1 > 0 for a positive definite inertia, so λ = 0: full decoupling of a realisable \
         system is impossible, for any number of mounts and fully populated K_mi.\n\n",
    );
}

fn section_plane(out: &mut String, refused: &[RefusedSelection]) {
    out.push_str("## 3. Mounting plane (k_xy = k_xz = 0) and classification\n\n");
    let mounts = Mount::symbolic_set(MountSet::Powertrain, 4);
    let row1 = in_mounting_plane(&condition_i(&mounts, Body::Powertrain)[0], &mounts);
    let _ = writeln!(
        out,
        "- (17a) in the mounting plane: {} — null, five equations remain (Section 5.1).",
        code(&row1)
    );
    let _ = writeln!(
        out,
        "- Row 1 of K_g2,m q_TRA with the powertrain mounts in the mounting plane: {} — so the \
         frame conditions (31) have no row-1 equation.\n",
        code(&coupling_column_row1(4))
    );
    out.push_str(
        "A selection has a closed form when all conditions but one are linear in the solved \
         locations with λ entering affinely, and the remaining one is quadratic in them. \
         Refused selections (from `xtask/kernels.toml`):\n\n",
    );
    for r in refused {
        let _ = writeln!(
            out,
            "- `{}` ({}; solved {}): {}",
            r.spec.name,
            r.spec.note,
            r.spec.solved.join(", "),
            r.refusal.reason
        );
        let what = match r.no_template {
            crate::template::NoTemplate::Unstable { .. } => "no template kernel either",
            _ => "no finite answer either",
        };
        let _ = writeln!(out, "  - {what}: {}", r.no_template);
        for b in &r.refusal.blocking {
            let _ = writeln!(
                out,
                "  - `{}` in {} with coefficient {}",
                b.term,
                b.equation,
                code(&b.coefficient)
            );
        }
    }
    out.push('\n');
    out.push_str(
        "With fully populated K_mi every solved r^y (r^z) brings k_xz (r^y)² ((k_xy (r^z)²) into \
         (17f) ((17e)), so besides (17d) a second row is nonlinear: no selection of lateral or \
         vertical locations has this closed form. The mounting plane is what makes Example II \
         solvable in closed form.\n\n",
    );
}

fn section_example_ii(out: &mut String, kernels: &[AffineKernel]) {
    out.push_str("## 4. Example II specialisation: (26a–e) and (27)\n\n");
    out.push_str(
        "Identical mounts in the mounting plane with alternating φx (k_yz,mi = (−1)^(i+1) k_yz,m1) \
         and γ of Eq. (25) (r0 = r_g1,m0 as `rx_m0`, γ as `gx_mi`):\n\n",
    );
    table(out, &compare::gamma_conditions());
    if let Some(k) = kernels
        .iter()
        .find(|k| k.meta.name == "cond_i_example_ii_n4")
    {
        out.push_str("Derived linear system of the Example II kernel (general per-mount stiffness, positions in m):\n\n");
        out.push_str("| row | A (columns ");
        out.push_str(&k.plan.solved.join(", "));
        out.push_str(") | b0 | b1 |\n|---|---|---|---|\n");
        for (r, row) in k.plan.matrix.iter().enumerate() {
            let cells: Vec<String> = row.iter().map(code).collect();
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} |",
                k.plan.linear_rows[r],
                cells.join(", "),
                code(&k.plan.rhs_constant[r]),
                code(&k.plan.rhs_lambda[r])
            );
        }
        let f = &k.plan.final_row;
        let _ = writeln!(
            out,
            "\nFinal row {}: constant {}, λ coefficient {}, quadratic terms:",
            f.label,
            code(&f.constant),
            code(&f.lambda)
        );
        for (j, kk, h) in &f.quadratic {
            let _ = writeln!(
                out,
                "- {} · {} · {}",
                k.plan.solved[*j],
                k.plan.solved[*kk],
                code(h)
            );
        }
        out.push('\n');
    }
}

fn section_least_squares(out: &mut String, ls: &LeastSquares) {
    out.push_str("## 5. Least squares of Example III (Section 5.3, Appendix A)\n\n");
    out.push_str(
        "Residuals from the derived conditions (mounting plane, (20) substituted, P4 = λ I_x1 \
         held), written through the sums P2, P3, P5, P6 of (22), (28) and the identity (23):\n\n",
    );
    out.push_str("| residual | source | in P |\n|---|---|---|\n");
    for (r, p) in ls.residuals.iter().zip(&ls.residuals_in_p) {
        let (name, source) = r.label.split_once(" = ").unwrap_or((&r.label, ""));
        let _ = writeln!(out, "| {name} | {source} | {} |", code(p));
    }
    let point_rank = generic_rank(&at_rational_point(&ls.a)).unwrap_or(0);
    let _ = writeln!(
        out,
        "\nRank (N = {}, solved {}):\n",
        ls.n_mounts,
        ls.solved.join(", ")
    );
    let _ = writeln!(
        out,
        "- {}: holds (expands to zero)",
        crate::theorem::NORMAL_EQUATIONS_FACTOR
    );
    let _ = writeln!(
        out,
        "- generic rank of D (exact, over the rational functions): {}",
        ls.rank
    );
    let _ = writeln!(
        out,
        "- rank of A at a rational parameter point: {point_rank} (a lower bound of its generic rank)"
    );
    let _ = writeln!(
        out,
        "- hence rank A = {} exactly and the nullity is {}: A_γ γ = Y_γ is not well posed.\n",
        ls.rank,
        ls.solved.len() - ls.rank
    );
    // The null space in the paper's specialisation is short enough to print.
    let g = compare::example_iii_gamma();
    let p_gamma: Vec<Atom> =
        ls.p.iter()
            .map(|e| identical_mounts_in_gamma(e, 4))
            .collect();
    let d_gamma = jacobian(&p_gamma, &g);
    if let Ok(basis) = null_space(&d_gamma) {
        out.push_str("Null space of A_γ in the paper's specialisation (identical mounts, γ = (γy_m1..4, γz_m2..4)), one basis vector per line:\n\n");
        for v in &basis {
            let cells: Vec<String> = v.iter().map(|e| display_as_is(&e.factor())).collect();
            let _ = writeln!(out, "- `({})`", cells.join(", "));
        }
        out.push('\n');
    }
    out.push_str(
        "The generated kernel therefore solves the reduced, well-posed normal equations \
         L^T L p = −L^T c(λ) for p = (P2, P3, P5, P6), takes the minimum-norm locations in γ \
         scaling that realise p, and only then solves (17d) for λ. Because (17d) is quadratic \
         in the locations, λ depends on which member of the null space is chosen: Example III's \
         λ is defined only together with that choice (here: minimum norm in γ).\n\n",
    );
    let all = compare::least_squares(ls);
    let (normal, rest): (Vec<Comparison>, Vec<Comparison>) =
        all.into_iter().partition(|c| c.equation.contains(" with "));
    table(out, &rest);
    let summarise = |which: &str| {
        let rows: Vec<&Comparison> = normal
            .iter()
            .filter(|c| c.equation.ends_with(which))
            .collect();
        let agree = rows.iter().filter(|c| c.verdict.agrees()).count();
        (agree, rows.len())
    };
    let (a1, n1) = summarise("printed ς");
    let (a2, n2) = summarise("derived ς");
    let _ = writeln!(
        out,
        "(A-14)–(A-21) against the Hessian and gradient of J in γ: with ς as printed {a1} of {n1} \
         entries agree; with the derived ς {a2} of {n2} agree, so the combination formulas are \
         right and every discrepancy comes from (A-10). Example with printed ς:\n"
    );
    if let Some(c) = normal.iter().find(|c| c.equation.ends_with("printed ς")) {
        let _ = writeln!(out, "- {}: {}\n", c.equation, verdict_cell(&c.verdict));
    }
}

fn section_frame(out: &mut String) {
    out.push_str("## 6. Frame mounts (31a–e), Example IV\n\n");
    out.push_str(
        "The decoupled frame: (K_g2,b + K_g2,m) q_TRA = λ M_g2 q_TRA with the same block formula \
         for the frame mounts and the column K_g2,m q_TRA (symbols `kn4_g2m`) known from the \
         powertrain design. Frame mounts in the mounting plane:\n\n",
    );
    table(out, &compare::frame(4));
    out.push_str(
        "The print's (31a, b) — and the first two rows of (32) built from them — carry the known \
         column with the opposite sign.\n\n",
    );
    section_frame_printed(out);
}

/// What the printed (31a, b) correspond to: the frame rows with the coupling stiffness of Eq. (14).
fn section_frame_printed(out: &mut String) {
    out.push_str("### What the print's (31a, b) are\n\n");
    out.push_str(
        "The coupled stiffness matrix carries the powertrain mounts' coupling as −K_g1,g2 (Eq. 14), \
         whose translational rows are the reaction on the powertrain due to the frame motion, \
         R^ε_g1,g2,mi = −R^ε_g2,mi. Row by row, −K_g1,g2 q_TRA against K_g2,m q_TRA (Eq. 11), \
         for fully populated powertrain mounts with r_g1,mi and r_g2,mi independent symbols:\n\n\
         | row of q_TRA column | −K_g1,g2 q_TRA = s × K_g2,m q_TRA |\n|---|---|\n",
    );
    for (row, s) in problem::coupling_against_known(4).iter().enumerate() {
        let cell = match s {
            Some(s) => format!("s = {s}, identically"),
            None => "no s: depends on r_g1,mi".to_string(),
        };
        let _ = writeln!(out, "| {} | {cell} |", row + 1);
    }
    out.push_str(
        "\nThe translational rows of the coupling stiffness are the negated rows of K_g2,m q_TRA, \
         the rotational ones are not rows of K_g2,m at all. Reading (31) as the frame rows with the \
         translational rows taking the coupling stiffness −K_g1,g2 q_TRA in place of K_g2,m q_TRA \
         (the rotational rows keep K_g2,m q_TRA), written in the known symbols `kn4_g2m` with the \
         signs of this table, against the printed (31a–e):\n\n",
    );
    table(
        out,
        &compare::frame_read(4, problem::FrameReading::CouplingTranslation),
    );
    out.push_str(
        "So the print is the derived frame condition with the reaction force on the powertrain, not \
         on the frame, in its translational rows: a sign of Eq. (14)'s coupling matrix carried into \
         (31a, b). `frame_example_iv_n4` solves the derived reading, `frame_example_iv_printed_n4` \
         this one (`--frame-condition printed`).\n\n",
    );
}

fn section_kernels(out: &mut String, affine: &[AffineKernel], ls: &[LeastSquaresKernel]) {
    out.push_str("## 7. Generated kernels (`generated/src/`)\n\n");
    out.push_str("| kernel | problem | N | solved | rank | nullity | operations (+, ×, ÷, √) |\n|---|---|---|---|---|---|---|\n");
    let metas = affine
        .iter()
        .map(|k| &k.meta)
        .chain(ls.iter().map(|k| &k.meta));
    for m in metas {
        let _ = writeln!(
            out,
            "| `{}` | {} | {} | {} | {} | {} | {} ({}, {}, {}, {}) |",
            m.name,
            m.problem,
            m.n_mounts,
            m.solved.join(", "),
            m.rank,
            m.nullity,
            m.ops.total(),
            m.ops.additions,
            m.ops.multiplications,
            m.ops.divisions,
            m.ops.square_roots
        );
    }
    out.push('\n');
    out.push_str(
        "Exact-condition kernels (condition (i), frame): the derived entries of A, b0, b1 and of \
         the final row as Symbolica-optimised straight-line code; an LU of A (row and column \
         equilibration, partial pivoting by compare-and-swap) giving x0 and x1; the quadratic \
         F(x0 + λ x1, λ) = 0 by the cancellation-free formula; then one Newton step per root \
         on the full system in (x, λ) — the linear rows A x − b0 − λ b1 and F(x, λ) evaluated \
         directly from the derived entries, the step in bordered form with the same LU \
         (δx = −A⁻¹r + x1 δλ). The step is what makes the kernels backward stable: x0 and \
         λ x1 can exceed x by 10⁴ and cancel, and the expanded quadratic coefficients are sums \
         of terms far larger than F, so the closed-form root alone leaves relative residuals \
         of up to ~10⁻⁹ on the assembled model (`cond_i_front_y_rear_z_n4`); after the step \
         they are at rounding level. Least-squares kernels solve (17d) as a quadratic along \
         the minimum-norm x(λ) and have no further exact rows to refine.\n\n",
    );
    out.push_str(
        "Every kernel of this table is written once, generic over a lane type, and \
         instantiated for one design (`eval`) and for blocks of 2, 4 or 8 designs \
         (`eval_batch`: structure of arrays, SSE2 / AVX2+FMA / AVX-512F chosen at run time): \
         the same operations in the same order, hence bitwise the same results. Decisions are \
         selects, not branches (pivoting, complex roots via √max(disc, 0) and a flag, \
         singular systems), and comparisons and selects are not counted above (the bound below counts them). The \
         least-squares kernels' two 4×4 solves keep the arithmetic of a textbook elimination \
         (a division by the pivot per multiplier and per back-substituted entry, the first row \
         of largest |entry| swapped in whole into the pivot position), with the swaps as \
         selects; their Gram matrix D_γ D_γ^T is summed on and above the diagonal only. In a \
         batched call a least-squares block takes the previous block's solution of the reduced \
         normal equations L^T L p = −L^T c(λ) (I_x1, I_xy1, I_xz1 and r_g1,g2 only) where its \
         system has that block's bits: the same operations on the same values.\n\n",
    );
    for meta in affine
        .first()
        .map(|k| &k.meta)
        .into_iter()
        .chain(ls.first().map(|k| &k.meta))
    {
        let _ = writeln!(
            out,
            "Operation count of `{}` by stage: {}.\n",
            meta.name, meta.ops_breakdown
        );
    }
    if let Some(meta) = affine.first().map(|k| &k.meta) {
        batched_bound(out, meta);
    }
}

/// The machine the batched kernels' lower bound is stated for: AMD Zen 3 (EPYC), AVX2 + FMA,
/// one 4-lane f64 register per value, no AVX-512. Pipe assignment of multiplications and
/// additions from AMD's Software Optimization Guide for Family 19h; the pipes of blends and
/// comparisons, the divider's rates and the clock measured on the machine (DEVELOPERS.md, "The
/// Example II kernel at this CPU's bound").
mod zen3 {
    pub const LANES: usize = 4;
    pub const CLOCK_GHZ: f64 = 3.09;
    /// vmulpd, vfmadd…pd and vblendvpd (the selects) on FP pipes 0 and 1.
    pub const MULTIPLY_PIPES: f64 = 2.0;
    /// vaddpd, vsubpd and vcmppd (the comparisons) on FP pipes 2 and 3.
    pub const ADD_PIPES: f64 = 2.0;
    /// vdivpd ymm and vsqrtpd ymm, cycles per instruction in the (unpipelined) divider.
    pub const DIVISION_CYCLES: f64 = 4.36;
    pub const SQUARE_ROOT_CYCLES: f64 = 8.3;
}

/// The per-design lower bound of the batched exact-condition kernel `meta` on [`zen3`]: every
/// counted operation, select and comparison of the lane-generic code is one vector instruction
/// per block of [`zen3::LANES`] designs, and the busiest pipe group bounds the time.
fn batched_bound(out: &mut String, meta: &crate::codegen::meta::KernelMeta) {
    use crate::codegen::lu;
    use crate::codegen::ops::Decisions;
    let Some(n) = meta.lu else {
        return;
    };
    let ops = meta.ops;
    // The factor, the solves for x0 and x1 and one solve per root's Newton step.
    let solve = lu::solve_counts(n).decisions;
    let decisions = lu::factor_counts(n).decisions
        + solve
        + solve
        + solve
        + solve
        + Decisions::quadratic_roots()
        + Decisions::refine_roots(n)
        + Decisions::batch_driver(meta.inputs.len(), n);
    let multiply = (ops.multiplications + decisions.selects) as f64 / zen3::MULTIPLY_PIPES;
    let add = (ops.additions + decisions.comparisons) as f64 / zen3::ADD_PIPES;
    let divide = ops.divisions as f64 * zen3::DIVISION_CYCLES
        + ops.square_roots as f64 * zen3::SQUARE_ROOT_CYCLES;
    let block = multiply.max(add).max(divide);
    let lanes = zen3::LANES as f64;
    let dominant = if block == multiply {
        "the multiplications and selects on pipes 0 and 1"
    } else if block == add {
        "the additions and comparisons on pipes 2 and 3"
    } else {
        "the divider"
    };
    let _ = writeln!(
        out,
        "Lower bound of the batched `{name}` on the CPU whose figures it uses (the machine \
         figures are constants of the report, measured once; on another CPU `cargo bench --bench \
         pipes` measures them, DEVELOPERS.md): AMD Zen 3 (EPYC) with AVX2 + FMA, four f64 lanes per register and no AVX-512 (the 8-lane AVX-512F path is \
         compiled but not taken there). In a block of {l} designs every operation, select and \
         comparison of the lane-generic code is one vector instruction. Zen 3 has four 256-bit \
         FP pipes: multiplications and fused multiply-adds on pipes 0 and 1, additions on pipes \
         2 and 3 (AMD's Software Optimization Guide for Family 19h); measured on the machine \
         with independent instruction streams (DEVELOPERS.md, \"The Example II kernel at this \
         CPU's bound\"): two vmulpd, vaddpd or vfmadd231pd per cycle, four per cycle for \
         vmulpd and vaddpd together, vblendvpd (a select) sharing pipes 0 and 1 with vmulpd, \
         vcmppd (a comparison) sharing pipes 2 and 3 with vaddpd, the bitwise operations (|x|, \
         masks) on every pipe, vdivpd in {div} cycles and vsqrtpd in {sqrt} cycles in the \
         divider, at {ghz} GHz. With the batched driver's input checks and output selects, a \
         block takes {mul} multiplications and {sel} selects ({multiply:.1} cycles on pipes 0 \
         and 1), {add_n} additions and {cmp} comparisons ({add:.1} cycles on pipes 2 and 3), \
         {div_n} divisions and {sqrt_n} square root ({divide:.1} cycles in the divider): at \
         least {block:.1} cycles per block, {per:.1} cycles or {ns:.1} ns per design, set by \
         {dominant}. Fused multiply-adds would not lower it: an FMA takes pipe 0 or 1 as a \
         multiplication does and only frees pipes 2 and 3; and the scalar kernel would have \
         to fuse the same products to stay bitwise equal to the batched one, which without the \
         FMA target feature is a library call per `f64::mul_add`.\n",
        name = meta.name,
        l = zen3::LANES,
        div = zen3::DIVISION_CYCLES,
        sqrt = zen3::SQUARE_ROOT_CYCLES,
        ghz = zen3::CLOCK_GHZ,
        mul = ops.multiplications,
        sel = decisions.selects,
        add_n = ops.additions,
        cmp = decisions.comparisons,
        div_n = ops.divisions,
        sqrt_n = ops.square_roots,
        per = block / lanes,
        ns = block / lanes / zen3::CLOCK_GHZ,
    );
}

fn section_alignment(out: &mut String, kernels: &[AlignmentKernel]) {
    out.push_str(
        "## 8. TRA alignment (30a–c), Appendix B

",
    );
    out.push_str(
        "The TRA direction of body j is the first column of (M'_θ,gj)^-1 (Eq. 3), i.e. of the \
         adjugate divided by det M'_θ,gj > 0; derived from the adjugate of the Eq. (2b) matrix in \
         inertial coordinates (symbols `…_inertial`):\n\n",
    );
    table(out, &compare::alignment());
    out.push_str(
        "I_x' does not enter the first column of the adjugate, so it cannot be an unknown. Each \
         selection below was solved exactly over the reals (Symbolica's polynomial system \
         solver); every branch is listed with the expressions that must not vanish.\n\n",
    );
    for k in kernels {
        let _ = writeln!(
            out,
            "### `{}`: unknowns {}\n",
            k.name,
            k.solution.unknowns.join(", ")
        );
        for (b, branch) in k.solution.branches.iter().enumerate() {
            let _ = writeln!(out, "Branch {}:\n", b + 1);
            for (u, v) in k.solution.unknowns.iter().zip(&branch.values) {
                let _ = writeln!(out, "- {u} = `{}`", display_as_is(&v.factor()));
            }
            out.push('\n');
        }
        let guards: Vec<String> = k
            .solution
            .guards
            .iter()
            .map(|g| format!("`{}`", display_as_is(&g.factor())))
            .collect();
        let _ = writeln!(
            out,
            "Generic when nonzero: {}. Kernel operations: {}.\n",
            guards.join(", "),
            k.ops.total()
        );
    }
}

/// The complete report.
pub fn render(
    proof: &Proof,
    affine: &[AffineKernel],
    ls: &[LeastSquaresKernel],
    templates: &[TemplateSelection],
    refused: &[RefusedSelection],
    example_iii: Option<&LeastSquares>,
    alignment: &[AlignmentKernel],
) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{}", crate::preamble::markdown());
    out.push_str("# Derivation report\n\n");
    out.push_str(
        "Every condition below is derived symbolically (Symbolica) from the matrix model of \
         Liette, Dreyer and Singh (2014), Eqs. (6)–(15); the printed equations were typed in \
         separately and are only compared against. Verdicts are symbolic: \"identical\" means \
         the difference expands to zero.\n\n",
    );
    section_conditions(&mut out);
    section_theorem(&mut out, proof);
    section_plane(&mut out, refused);
    section_example_ii(&mut out, affine);
    if let Some(d) = example_iii {
        section_least_squares(&mut out, d);
    }
    section_frame(&mut out);
    section_kernels(&mut out, affine, ls);
    section_templates(&mut out, templates);
    section_sensitivity(&mut out, affine, ls, templates, alignment);
    section_alignment(&mut out, alignment);
    out
}

fn section_sensitivity(
    out: &mut String,
    affine: &[AffineKernel],
    ls: &[LeastSquaresKernel],
    templates: &[TemplateSelection],
    alignment: &[AlignmentKernel],
) {
    out.push_str(
        "## 7b. Sensitivity kernels: every kernel's equations linearised

",
    );
    out.push_str(
        "A kernel root solves F(u, λ; p) = 0 for the solved values u and λ from the fixed inputs \
         p, so ∂(u, λ)/∂p = −[∂F/∂u ∂F/∂λ]⁻¹ ∂F/∂p. `EQUATION_JACOBIANS` has, per kernel, \
         `<name>_equation_jacobian(p, u, λ)`: F, ∂F/∂(u, λ) and ∂F/∂p_k for every input k at the \
         point. F is the kernel's own equations, the ones its last Newton step (or polish) \
         solves: for a closed-form kernel the linear rows A x − b0 − λ b1 and the final row, for \
         a template kernel its polynomial system (linear in its coefficients c(p)), for a \
         least-squares kernel x − (x0 + λ x1), where x0 + λ x1 is the minimum-norm solution of \
         its normal equations (Section 5) at λ, and (17d) — the stationarity conditions with the \
         minimum-norm choice in the family of minimisers. The derivatives are forward-mode \
         differentiation (dual numbers, the support code's `Dual` lane) of the same generated \
         straight-line code the kernel runs: the entry code once per input seeded (and once \
         unseeded), the residual code once per unknown seeded; for a template kernel ∂F/∂p_k is \
         F with c replaced by ∂c/∂p_k, and ∂F/∂(u, λ) its own Jacobian code; for least squares \
         the reduced and the minimum-norm solves run in forward mode too. Exact to rounding, \
         and no new expressions: the generated text grows by one call per kernel. The solve is \
         the runtime's (`LinearisedRoot`: an SVD of the column-scaled, row-equilibrated \
         [∂F/∂u ∂F/∂λ], which also reports the condition number), not the kernel's LU, because \
         the runtime chains ∂F/∂p to the design's parameters first (`design::kernel_sensitivity`) \
         and the same solve serves the model path. The TRA alignment kernels (Section 8) have \
         their equations (30a–c), F(u; p) = ρ'_n1,g1 det M'_g1 − τ ρ'_n1,g2 det M'_g2 for their \
         three unknowns u (no λ), emitted once more as straight-line code over (p, u) and run \
         the same way (`AlignmentInfo::jacobian`: once per input and once per unknown seeded); \
         the runtime solves ∂u/∂p = −(∂F/∂u)⁻¹ ∂F/∂p with the same `LinearisedRoot` \
         (`design::alignment_sensitivity`, `rollaxis align --sensitivity`). Their p are the \
         inertia entries in the bodies' inertial axes, the design's own parameters, so no chain \
         is needed.\n\n",
    );
    out.push_str(
        "| kernel | F | rows | unknowns (u, λ) | inputs p | entry-code runs in forward mode |\n|---|---|---|---|---|---|\n",
    );
    let metas = affine
        .iter()
        .map(|k| (&k.meta, "closed form"))
        .chain(ls.iter().map(|k| (&k.meta, "least squares")));
    for (m, kind) in metas {
        let n = m.solved.len();
        let _ = writeln!(
            out,
            "| `{}` | {kind} | {} | {} | {} | {} |",
            m.name,
            n + 1,
            n + 1,
            m.inputs.len(),
            m.inputs.len() + 1
        );
    }
    for t in templates {
        let coefficients = t
            .plan
            .system
            .equations
            .iter()
            .flat_map(|e| e.terms.iter())
            .count();
        let _ = writeln!(
            out,
            "| `{}` | template ({} coefficients) | {} | {} | {} | {} |",
            t.spec.name,
            coefficients,
            t.plan.system.equations.len(),
            t.plan.system.n_unknowns(),
            t.kernel.n_inputs,
            t.kernel.n_inputs + 1
        );
    }
    for k in alignment {
        let _ = writeln!(
            out,
            "| `{}` | alignment (30a–c), {} operations | 3 | {} (no λ) | {} | {} |",
            k.name,
            k.equation_ops.total(),
            k.solution.unknowns.len(),
            k.inputs.len(),
            k.inputs.len() + k.solution.unknowns.len()
        );
    }
    out.push('\n');
}

fn section_templates(out: &mut String, templates: &[TemplateSelection]) {
    out.push_str(
        "## 7a. Elimination-template kernels

",
    );
    out.push_str(
        "Selections of `xtask/kernels.toml` that have no closed form are solved by an elimination \
         template when their equations have finitely many solutions. Gröbner bases (grevlex) of \
         random instances over Z_p (p = 32003, 1000003, 2147483629; two instances each, the same \
         zero pattern of K_mi as real designs) give the generic solution count and the standard \
         monomials (quotient basis); all instances must agree. Equations linear in every unknown \
         are solved first for as many unknowns outside the basis (\"from the linear rows\": at \
         run time an LU of those rows gives them as affine functions of the others, which are \
         substituted into the remaining equations; the quotient ring is the same, so the basis \
         is too), and the template is built on the reduced equations in the kept unknowns. The \
         template multiplies the equations by monomials until the reducible monomials (every unknown × basis, and every \
         unknown not in the basis) are pivots after the excessive ones; rows are pruned greedily \
         and the result is checked on the other instances. The action matrix is a fixed linear form of \
         the multiplication matrices of two unknowns: a single action unknown fails on designs \
         where it takes one value at every solution (mounts 1 and 3 tilted by the Euler angles (30°, 12°, 5°), 2 and 4 by the \
         mirrored angles, fix ry_m1). Where the reduced equations are three rows a λ + q(x, y) = 0 in two kept \
         locations and λ (a a number: λ multiplies inertia entries only and the linear rows have \
         no λ, so no product of λ survives the substitution; q of degree ≤ 2), the kernel skips \
         the template on a fast path (\"quartic\"): the row with the largest |a| gives λ, the other \
         two with λ eliminated are two conics Cᵢ = aᵢ y² + bᵢ(x) y + cᵢ(x), their resultant in y \
         D² − E F (D = a₁c₂ − a₂c₁, E = a₁b₂ − a₂b₁, F = b₁c₂ − b₂c₁) is a quartic in x whose real \
         roots are isolated between its derivative's, y = −D/E from a₂C₁ − a₁C₂ = −(E y + D), λ \
         from its row, then the eliminated locations and the same Newton polish on the full \
         equations. The generator checks at random instances over every prime that the quartic \
         has the Gröbner count of distinct roots (degree 4, coprime to its derivative), so each \
         root is the x of one solution. A design whose quartic has a leading coefficient ~0 (a \
         solution at infinity), close roots, E ~0 at a root (two solutions sharing x), or a root \
         that fails the polish takes the template instead. Every template kernel also has a batched \
         entry point (`eval_batch`: input columns, the coefficients of a block of designs — four \
         on AVX2 — at a time, then each design's scalar path; the results are the scalar \
         kernel's bit for bit). Selections without a finite answer \
         are refused in Section 3 with the dimension and free unknowns, or with the count of \
         independent equations. Numerical stability: `generated/STABILITY.md` \
         (`cargo xtask stability`).\n\n",
    );
    out.push_str(
        "| kernel | solved | no closed form because | solutions | from the linear rows | basis | template | quartic |\n|---|---|---|---|---|---|---|---|\n",
    );
    for t in templates {
        let names: Vec<String> = t
            .plan
            .template_unknowns()
            .iter()
            .map(|&i| t.plan.system.unknowns[i].clone())
            .collect();
        let eliminated = match &t.plan.reduction {
            Some(r) => r
                .eliminated
                .iter()
                .map(|&i| t.plan.system.unknowns[i].as_str())
                .collect::<Vec<_>>()
                .join(", "),
            None => "—".to_string(),
        };
        let basis: Vec<String> = t
            .plan
            .template
            .basis
            .iter()
            .map(|m| match crate::closed_form::monomial_name(m, &names) {
                n if n.is_empty() => "1".to_string(),
                n => n,
            })
            .collect();
        let quartic = match &t.plan.conics {
            Some(c) => format!("in {}, then {}, λ", names[c.x], names[c.y]),
            None => "—".to_string(),
        };
        let _ = writeln!(
            out,
            "| `{}` | {}, λ | {} | {} | {} | {} | {}×{} ({} excessive, {} reducible, {} basis) | {} |",
            t.spec.name,
            t.spec.solved.join(", "),
            t.refusal.reason,
            t.plan.solutions(),
            eliminated,
            basis.join(", "),
            t.plan.template.rows.len(),
            t.plan.template.columns().len(),
            t.plan.template.excessive.len(),
            t.plan.template.reducible.len(),
            t.plan.template.basis.len(),
            quartic
        );
    }
    out.push('\n');
}
