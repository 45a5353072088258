//! The template generator's classification: selections with finitely many solutions get a
//! quotient basis and a template, positive-dimensional ones are refused with their dimension and
//! free unknowns, overdetermined ones with the count of independent equations. Symbolica runs
//! single-threaded: `cargo test -p rollaxis-derive -- --test-threads=1`.

use rollaxis_derive::problem::Plane;
use rollaxis_derive::selection::Selection;
use rollaxis_derive::spec::{KernelSpec, ProblemKind};
use rollaxis_derive::template::{self, NoTemplate};

fn selection(plane: Plane, mounts: usize, solved: &[&str]) -> (Selection, Vec<String>) {
    let spec = KernelSpec {
        name: "test".into(),
        problem: ProblemKind::ConditionI,
        mounts,
        plane,
        solved: solved.iter().map(|s| s.to_string()).collect(),
        note: String::new(),
        unstable: None,
    };
    (Selection::new(&spec).unwrap(), spec.solved)
}

#[test]
fn example_iii_unknowns_with_exact_condition_i_are_positive_dimensional() {
    let solved = [
        "ry_m1", "ry_m2", "ry_m3", "ry_m4", "rz_m2", "rz_m3", "rz_m4",
    ];
    let (s, solved) = selection(Plane::Mounting, 4, &solved);
    let equations = s.system.equations.len();
    match template::plan(&s.system.equations, &solved) {
        Err(NoTemplate::PositiveDimensional { dimension, free }) => {
            // Independent equations cut one dimension each: unknowns (with λ) minus equations.
            assert_eq!(dimension, solved.len() + 1 - equations);
            assert_eq!(free.len(), dimension);
            assert!(free.iter().all(|f| solved.contains(f) || f == "lambda"));
        }
        other => panic!("expected a positive-dimensional refusal, got {other:?}"),
    }
}

#[test]
fn the_example_ii_selection_with_tilted_mounts_is_overdetermined() {
    let (s, solved) = selection(Plane::General, 4, &["ry_m2", "ry_m4", "rz_m2", "rz_m4"]);
    // With k_xy, k_xz ≠ 0, (17a) no longer drops out: six rows for five unknowns.
    assert_eq!(s.system.equations.len(), 6);
    match template::plan(&s.system.equations, &solved) {
        Err(NoTemplate::Inconsistent {
            independent,
            unknowns,
        }) => {
            assert_eq!(unknowns, solved.len() + 1);
            assert_eq!(independent, s.system.equations.len());
            assert!(independent > unknowns);
        }
        other => panic!("expected an overdetermined refusal, got {other:?}"),
    }
}

#[test]
fn a_finite_selection_gets_an_order_ideal_basis_and_a_template_that_holds() {
    let (s, solved) = selection(Plane::Mounting, 4, &["rx_m2", "ry_m2", "rz_m4", "ry_m4"]);
    let plan = template::plan(&s.system.equations, &solved).expect("finite selection");
    let t = &plan.template;
    let n = plan.template_unknowns().len();
    // The standard monomials contain 1 and every divisor of each of their members.
    assert_eq!(t.basis[0], vec![0; n]);
    for b in &t.basis {
        for i in 0..n {
            if b[i] > 0 {
                let mut d = b.clone();
                d[i] -= 1;
                assert!(
                    t.basis.contains(&d),
                    "{d:?} divides {b:?} but is not standard"
                );
            }
        }
    }
    // Square system: at most the Bézout number of solutions.
    let bezout: u32 = plan.system.equations.iter().map(|e| e.degree()).product();
    assert!(plan.solutions() as u32 <= bezout);
    // Every reducible monomial is a pivot after the excessive columns, so the template has at
    // least as many rows as eliminated columns.
    assert!(t.rows.len() >= t.n_elim());
}

/// K_mi is linear in the principal stiffnesses (Eq. 5) and λ multiplies the inertia only, so
/// condition (i) is linear in (k'', λ): one solution.
#[test]
fn principal_stiffnesses_of_two_mounts_have_one_solution() {
    let (s, solved) = selection(Plane::Mounting, 4, &["ky_m2", "kz_m2", "ky_m4", "kz_m4"]);
    assert!(s.solves_stiffness() && s.closed_form().is_err());
    let plan = template::plan(&s.system.equations, &solved).expect("finite selection");
    assert_eq!(plan.solutions(), 1);
    assert_eq!(plan.template.actions.len(), 2);
}

#[test]
fn all_six_principal_stiffnesses_of_two_tilted_mounts_leave_one_free() {
    let solved = ["kx_m2", "ky_m2", "kz_m2", "kx_m4", "ky_m4", "kz_m4"];
    let (s, solved) = selection(Plane::General, 4, &solved);
    assert_eq!(s.system.equations.len(), 6);
    match template::plan(&s.system.equations, &solved) {
        Err(NoTemplate::PositiveDimensional { dimension, free }) => {
            assert_eq!((dimension, free.len()), (1, 1), "{free:?}");
        }
        other => panic!("expected a positive-dimensional refusal, got {other:?}"),
    }
}

/// A finite selection whose template kernel missed the stability targets stays refused: with
/// `unstable`, `generate` emits no kernel for it and records the measured reason and its
/// solution count in DERIVATION.md; without `unstable` it refuses to list a finite selection as
/// refused at all.
#[test]
fn an_unstable_finite_selection_is_refused_with_its_measured_reason() {
    let name = "cond_i_same_mount_x_and_y_unstable_test";
    let fields = r#"problem = "condition_i"
mounts = 4
solved = ["rx_m2", "ry_m2", "rz_m4", "ry_m4"]
note = "test""#;
    let reason = "measured in this test: the reason string is carried through verbatim";
    let spec = format!("[[refused]]\nname = \"{name}\"\n{fields}\nunstable = \"{reason}\"\n");
    let files = rollaxis_derive::generate::generate(&spec).expect("an unstable refusal generates");
    let file = |path: &str| {
        files
            .iter()
            .find(|f| f.path == path)
            .map(|f| f.contents.clone())
            .unwrap_or_else(|| panic!("{path} not generated"))
    };
    let derivation = file("generated/DERIVATION.md");
    // Every Rust file of the generated crate.
    let kernels: String = files
        .iter()
        .filter(|f| f.path.ends_with(".rs"))
        .map(|f| f.contents.as_str())
        .collect();
    let (s, solved) = selection(Plane::Mounting, 4, &["rx_m2", "ry_m2", "rz_m4", "ry_m4"]);
    let solutions = template::plan(&s.system.equations, &solved)
        .expect("finite selection")
        .solutions();
    let line = derivation
        .lines()
        .find(|l| l.contains(reason))
        .expect("DERIVATION.md carries the measured reason");
    assert!(line.contains("misses the stability targets"), "{line}");
    assert!(line.contains(&format!("{solutions} solutions")), "{line}");
    assert!(derivation.contains(name));
    assert!(!kernels.contains(&format!("fn {name}(")));
    assert!(!kernels.contains(&format!("name: \"{name}\"")));

    let without = format!("[[refused]]\nname = \"{name}\"\n{fields}\n");
    let Err(err) = rollaxis_derive::generate::generate(&without) else {
        panic!("a finite selection listed as refused without `unstable` generates");
    };
    assert!(
        err.contains(name) && err.contains("make it a kernel"),
        "{err}"
    );
}

/// The fixed pivot order of a template, checked by an elimination of its own on instances the
/// generator never saw (another seed, every prime): each column's fixed pivot is nonzero, every
/// row left with an entry in the column is one of the step's targets, and every column where the
/// pivot row has an entry is one of its updates — so the kernel's fixed-order updates are the
/// whole elimination. The same for the alternative order, which has pivot rows of its own.
#[test]
fn the_fixed_pivot_order_covers_the_elimination_of_unseen_instances() {
    use rollaxis_derive::template::build::times;
    use rollaxis_derive::template::field::{Field, PRIMES, Rng};
    let (s, solved) = selection(
        Plane::General,
        4,
        &["ry_m1", "ry_m2", "rz_m2", "ry_m4", "rz_m4"],
    );
    let plan = template::plan(&s.system.equations, &solved).expect("finite selection");
    let t = &plan.template;
    let differ = plan
        .order
        .steps
        .iter()
        .zip(&plan.alternative.steps)
        .filter(|(a, b)| a.pivot != b.pivot)
        .count();
    assert!(differ > 0, "the alternative order has pivots of its own");
    for order in [&plan.order, &plan.alternative] {
        assert_eq!(order.steps.len(), t.n_elim());
        let mut pivots: Vec<usize> = order.steps.iter().map(|s| s.pivot).collect();
        pivots.sort_unstable();
        pivots.dedup();
        assert_eq!(pivots.len(), t.n_elim(), "one pivot row per column");
        let columns = t.columns();
        let mut rng = Rng(0xC0FF_EE00);
        for p in PRIMES {
            let f = Field { p };
            let instance = plan.template_instance(f, &mut rng);
            let mut m: Vec<Vec<u64>> = t
                .rows
                .iter()
                .map(|(eq, shift)| {
                    let mut row = vec![0u64; columns.len()];
                    for (mono, c) in &instance[*eq] {
                        if let Some(k) = columns.iter().position(|x| *x == times(mono, shift)) {
                            row[k] = (row[k] + c) % p;
                        }
                    }
                    row
                })
                .collect();
            let mut used = vec![false; m.len()];
            for (k, step) in order.steps.iter().enumerate() {
                let pivot = step.pivot;
                assert!(m[pivot][k] != 0, "p = {p}: pivot of column {k} vanishes");
                used[pivot] = true;
                for (j, &v) in m[pivot].iter().enumerate().skip(k + 1) {
                    assert!(
                        v == 0 || step.updates.contains(&j),
                        "p = {p}: column {j} of pivot row {pivot} is not an update of step {k}"
                    );
                }
                let inv = f.inv(m[pivot][k]);
                let pivot_row = m[pivot].clone();
                for r in 0..m.len() {
                    if used[r] || m[r][k] == 0 {
                        continue;
                    }
                    assert!(
                        step.targets.contains(&r),
                        "p = {p}: row {r} not a target of step {k}"
                    );
                    let factor = f.mul(m[r][k], inv);
                    for j in k..columns.len() {
                        m[r][j] = f.sub(m[r][j], f.mul(factor, pivot_row[j]));
                    }
                }
            }
        }
    }
}

/// The tilted four-mount selection has three equations linear in every unknown, (17a–c): three
/// locations outside the quotient basis are solved from them, and the template is built on the
/// other three equations in the kept unknowns (two locations and λ), far smaller than on all six.
/// Over Z_p at instances and points the generator never saw: the affine forms solve the linear
/// rows, and each reduced equation at the kept values is the original equation at the kept values
/// and the eliminated ones from their affine forms (the expansion of every term is right).
#[test]
fn the_linear_rows_are_solved_first_and_the_reduced_equations_are_the_substituted_ones() {
    use rollaxis_derive::template::field::{Field, PRIMES, Rng};
    use rollaxis_derive::template::linear::{affine_forms, flat, reduced_instance};
    let (s, solved) = selection(
        Plane::General,
        4,
        &["ry_m1", "ry_m2", "rz_m2", "ry_m4", "rz_m4"],
    );
    let plan = template::plan(&s.system.equations, &solved).expect("finite selection");
    let r = plan.reduction.as_ref().expect("three linear rows");
    let names: Vec<&str> = r
        .eliminated
        .iter()
        .map(|&i| plan.system.unknowns[i].as_str())
        .collect();
    assert_eq!(names, ["ry_m1", "ry_m2", "rz_m2"]);
    assert_eq!(r.linear.len(), 3);
    assert_eq!(r.equations.len(), 3);
    assert_eq!(plan.solutions(), 4);
    // Rows × columns, against 70 × 74 on all six unknowns.
    assert!(plan.template.rows.len() * plan.template.columns().len() < 70 * 74 / 10);
    let value = |terms: &[(Vec<u32>, u64)], x: &[u64], f: Field| -> u64 {
        terms.iter().fold(0, |acc, (m, c)| {
            let v = m
                .iter()
                .zip(x)
                .fold(*c, |v, (&e, &xi)| (0..e).fold(v, |v, _| f.mul(v, xi)));
            (acc + v) % f.p
        })
    };
    let mut rng = Rng(0xAFF1_2E00);
    for p in PRIMES {
        let f = Field { p };
        let full = plan.system.instance(f, &mut rng);
        let forms = affine_forms(f, &plan.system, r, &flat(&plan.system, &full)).expect("regular");
        let reduced = reduced_instance(f, &plan.system, r, &full).expect("regular");
        let kept: Vec<u64> = r.kept.iter().map(|_| rng.nonzero(f)).collect();
        let mut x = vec![0u64; plan.system.n_unknowns()];
        for (&k, &v) in r.kept.iter().zip(&kept) {
            x[k] = v;
        }
        for (form, &e) in forms.iter().zip(&r.eliminated) {
            x[e] = kept
                .iter()
                .enumerate()
                .fold(form[0], |acc, (j, &v)| (acc + f.mul(form[1 + j], v)) % p);
        }
        for &l in &r.linear {
            assert_eq!(value(&full[l], &x, f), 0, "p = {p}: linear row {l}");
        }
        let others: Vec<usize> = (0..full.len()).filter(|e| !r.linear.contains(e)).collect();
        for (reduced_eq, &e) in reduced.iter().zip(&others) {
            assert_eq!(
                value(reduced_eq, &kept, f),
                value(&full[e], &x, f),
                "p = {p}: equation {e}"
            );
        }
    }
}

/// The tilted four-mount selection's reduced equations are λ times a number plus a quadratic in
/// the two kept locations (no linear row has λ, so no product of λ survives the substitution):
/// one row gives λ, the other two with λ eliminated are two conics, and their resultant in y is a
/// quartic in x (the kernel's fast path instead of the template's eigen step). Over Z_p at
/// instances the generator never saw, made to vanish at a random point by their constant terms:
/// the quartic vanishes at the point's x, y = −D/E and λ from the eliminating row give the
/// point back, and at the instances themselves the quartic has the Gröbner count of distinct
/// roots (degree four, coprime to its derivative). A selection with three solutions (the same
/// mount's x and y) has no conic form and keeps the template path.
#[test]
fn the_tilted_selection_is_two_conics_after_lambda_and_their_quartic_vanishes_at_the_solutions() {
    use rollaxis_derive::template::conics::{
        self, SLOTS, W, conics_of, degree, quartic, quartic_separates, resultant_parts,
    };
    use rollaxis_derive::template::field::{Field, PRIMES, Rng};
    let (s, solved) = selection(
        Plane::General,
        4,
        &["ry_m1", "ry_m2", "rz_m2", "ry_m4", "rz_m4"],
    );
    let plan = template::plan(&s.system.equations, &solved).expect("finite selection");
    let c = plan.conics.as_ref().expect("conic form");
    let r = plan.reduction.as_ref().expect("linear rows");
    assert_eq!(plan.system.unknowns[r.kept[c.w]], "lambda");
    // The slots' monomials, in the order of `SLOTS`, at a point (x, y, λ).
    let at = |x: u64, y: u64, l: u64, f: Field| -> [u64; SLOTS] {
        [1, x, y, l, f.mul(x, x), f.mul(x, y), f.mul(y, y)]
    };
    let mut rng = Rng(0xC0_41C5_7E57);
    for p in PRIMES {
        let f = Field { p };
        for _ in 0..3 {
            let instance = plan.template_instance(f, &mut rng);
            let mut rows = c.rows(&instance).expect("every term in a slot");
            assert!(quartic_separates(f, &rows, plan.solutions()), "p = {p}");
            let (x, y, l) = (rng.nonzero(f), rng.nonzero(f), rng.nonzero(f));
            let point = at(x, y, l, f);
            for row in &mut rows {
                let v = row
                    .iter()
                    .zip(&point)
                    .fold(0, |acc, (&a, &m)| (acc + f.mul(a, m)) % p);
                row[0] = f.sub(row[0], v);
            }
            let (pair, pivot) = conics_of(f, &rows).expect("a row with λ");
            let q = quartic(f, &pair);
            assert_eq!(degree(&q), Some(plan.solutions()), "p = {p}");
            assert_eq!(
                conics::value(f, &q, x),
                0,
                "p = {p}: the quartic at the point's x"
            );
            let (d, e, _) = resultant_parts(f, &pair);
            let ex = conics::value(f, &e, x);
            assert_ne!(ex, 0, "p = {p}: E at a generic point");
            let y_back = f.mul(f.sub(0, conics::value(f, &d, x)), f.inv(ex));
            assert_eq!(y_back, y, "p = {p}: y from the conics' linear combination");
            let row = &rows[pivot];
            let rest = (0..SLOTS)
                .filter(|&s| s != W)
                .fold(0, |acc, s| (acc + f.mul(row[s], point[s])) % p);
            assert_eq!(f.mul(f.sub(0, rest), f.inv(row[W])), l, "p = {p}: λ back");
        }
    }
    let (s, solved) = selection(Plane::Mounting, 4, &["rx_m2", "ry_m2", "rz_m4", "ry_m4"]);
    let plan = template::plan(&s.system.equations, &solved).expect("finite selection");
    assert_eq!(plan.solutions(), 3);
    assert!(plan.conics.is_none());
}
