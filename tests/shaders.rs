//! Every WGSL file in `shaders/` parses and validates with naga (the same front end wgpu
//! uses), and the gear shader's uniform block has the layout of `render::Globals`.

use std::path::Path;

fn modules() -> Vec<(String, naga::Module, naga::valid::ModuleInfo)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut out = Vec::new();
    for entry in std::fs::read_dir(&dir).expect("shaders/ exists") {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "wgsl") {
            let name = path.display().to_string();
            let source = std::fs::read_to_string(&path).unwrap();
            let module = naga::front::wgsl::parse_str(&source)
                .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&source)));
            let info = naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::default(),
            )
            .validate(&module)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&source)));
            out.push((name, module, info));
        }
    }
    out
}

#[test]
fn every_wgsl_file_validates() {
    let found = modules();
    // At least the gear pass; a new shader is picked up without touching this test.
    assert!(
        found.iter().any(|(n, ..)| n.ends_with("gears.wgsl")),
        "{:?}",
        found.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    for (name, module, _) in &found {
        assert!(!module.entry_points.is_empty(), "{name} has no entry point");
    }
}

#[cfg(feature = "gui")]
#[test]
fn gear_uniforms_and_vertices_match_the_rust_structs() {
    use gearscope::render::{Globals, scene::Vertex};
    let (_, module, _) = modules()
        .into_iter()
        .find(|(n, ..)| n.ends_with("gears.wgsl"))
        .unwrap();
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).unwrap();
    let (_, g) = module
        .global_variables
        .iter()
        .find(|(_, v)| v.name.as_deref() == Some("g"))
        .expect("uniform g");
    // WGSL's uniform layout must equal the #[repr(C)] struct byte for byte in size.
    assert_eq!(layouter[g.ty].size as usize, size_of::<Globals>());
    let vs = module
        .entry_points
        .iter()
        .find(|e| e.name == "vs_main")
        .unwrap();
    let naga::TypeInner::Struct { members, .. } = &module.types[vs.function.arguments[0].ty].inner
    else {
        panic!("vs_main takes a struct");
    };
    // pos_m (vec2<f32>), body, slot, flags (u32): 8 + 3 × 4 bytes.
    assert_eq!(members.len(), 4);
    assert_eq!(size_of::<Vertex>(), 20);
}
