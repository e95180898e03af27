//! `gearscope-fuzz TARGET`: one of `gearscope::fuzz::TARGETS` under AFL++ (input on
//! stdin, persistent mode). Built and run by scripts/fuzz.sh with `cargo afl`.

fn main() {
    let name = std::env::args().nth(1).unwrap_or_default();
    let Some(&(_, body)) = gearscope::fuzz::TARGETS.iter().find(|t| t.0 == name) else {
        let names: Vec<&str> = gearscope::fuzz::TARGETS.iter().map(|t| t.0).collect();
        eprintln!(
            "usage: gearscope-fuzz TARGET, TARGET one of {}",
            names.join(", ")
        );
        std::process::exit(2);
    };
    afl::fuzz!(|data: &[u8]| {
        body(data);
    });
}
