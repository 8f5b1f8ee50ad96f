// Vertex merging left out (BDPT, LT): shade_camera's merge call is under `if VERTEX_MERGING`.
fn merge_vertices(path: SubpathState, si: Interaction, m: Material, wo: vec3f, t: u32, mp: MergeParams) {}
