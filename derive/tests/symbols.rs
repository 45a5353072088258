//! The symbol helpers every other test relies on: parsed text and built expressions name the
//! same symbols, and the report's rendering is canonical and parses back to the expression.

use rollaxis_derive::symbols::{LAMBDA, display, parse_expr, var};
use symbolica::prelude::*;

#[test]
fn parsed_names_are_the_built_symbols_and_display_parses_back() {
    let built = (&var("a") + &var("b")).pow(Atom::num(2)) - &var(LAMBDA) * &var("b");
    let parsed = parse_expr("(a+b)^2 - lambda*b");
    assert!((&built - &parsed).expand().is_zero());
    // A name outside the namespace is another symbol: the comparison above can fail.
    let foreign = parse!("(a+b)^2 - lambda*b");
    assert!(!(&built - &foreign).expand().is_zero());
    let shown = display(&built);
    assert!(!shown.contains("rollaxis::"), "{shown}");
    assert_eq!(shown, display(&parsed), "rendering is canonical");
    assert!((&parse_expr(&shown) - &built).expand().is_zero(), "{shown}");
}
