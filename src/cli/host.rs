//! The host CPU, as `bench` reports it: a CPU adapter's speed depends on it (lavapipe compiles
//! its shaders for the host's vector extensions), so a before/after comparison is only one when
//! both ran on the same kind of host. Session 33 found the project's machine had moved from an
//! AVX-512 EPYC to an AVX2-only one between sessions, with the code before #9 1.6× slower there.

/// "MODEL (family F, model M), N cores, VECTOR" from /proc/cpuinfo's text; None when it names
/// no processor.
pub fn describe_cpuinfo(text: &str) -> Option<String> {
    let field = |key: &str| {
        text.lines().find_map(|l| {
            let (k, v) = l.split_once(':')?;
            (k.trim() == key).then(|| v.trim().to_string())
        })
    };
    let model_name = field("model name")?;
    let cores = text.lines().filter(|l| l.split_once(':').is_some_and(|(k, _)| k.trim() == "processor")).count();
    let flags = field("flags").unwrap_or_default();
    let has = |f: &str| flags.split_whitespace().any(|x| x == f);
    let vector = if has("avx512f") {
        "AVX-512"
    } else if has("avx2") {
        "AVX2, no AVX-512"
    } else {
        "no AVX2"
    };
    let ids = match (field("cpu family"), field("model")) {
        (Some(f), Some(m)) => format!(" (family {f}, model {m})"),
        _ => String::new(),
    };
    Some(format!("{model_name}{ids}, {cores} cores, {vector}"))
}

/// This machine's CPU, or "unknown" where /proc/cpuinfo is not readable.
pub fn describe() -> String {
    std::fs::read_to_string("/proc/cpuinfo").ok().and_then(|t| describe_cpuinfo(&t)).unwrap_or_else(|| "unknown".to_string())
}

#[cfg(test)]
mod tests {
    use super::describe_cpuinfo;

    const ZEN3: &str = "processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 25\nmodel\t\t: 1\nmodel name\t: AMD EPYC\nflags\t\t: fpu sse2 avx avx2 fma\n\nprocessor\t: 1\nvendor_id\t: AuthenticAMD\ncpu family\t: 25\nmodel\t\t: 1\nmodel name\t: AMD EPYC\nflags\t\t: fpu sse2 avx avx2 fma\n";

    #[test]
    fn names_model_ids_cores_and_vector_width() {
        assert_eq!(describe_cpuinfo(ZEN3).as_deref(), Some("AMD EPYC (family 25, model 1), 2 cores, AVX2, no AVX-512"));
        let zen4 = ZEN3.replace("model\t\t: 1", "model\t\t: 17").replace("avx2 fma", "avx2 fma avx512f avx512vl");
        assert_eq!(describe_cpuinfo(&zen4).as_deref(), Some("AMD EPYC (family 25, model 17), 2 cores, AVX-512"));
        // "model name" must not be read as "model".
        assert!(!describe_cpuinfo(ZEN3).unwrap().contains("model AMD"));
        assert_eq!(describe_cpuinfo("nothing here"), None);
    }
}
