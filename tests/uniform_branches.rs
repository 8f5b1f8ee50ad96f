//! No stage branches on uniform-buffer values alone. Mesa 22.3's lavapipe looks for `if`
//! conditions and loop bounds that depend only on uniforms and constants
//! (lvp_inline_uniforms.c); for a pipeline that has one it clones the shader at every bind,
//! substitutes the values, optimises, and where that shrank it enough builds and compiles a new
//! shader (lvp_execute.c `update_inline_shader_state`). Path tracing's megakernel did so at every
//! batch: a whole LLVM compile per batch on a machine whose shader cache does not hold it yet
//! (docs/performance.md, session 21). Per-scene facts are override constants instead, and
//! per-render values reach control flow only through selects or together with per-invocation
//! values.
//!
//! The check is an abstract interpretation of naga's IR, flow-sensitive over local variables and
//! through function calls (as NIR sees the code once it is inlined): every value is a constant,
//! uniform (computed from uniform-buffer loads at constant offsets and constants alone) or
//! varying, and a branch condition, switch selector or loop exit test that is uniform fails the
//! test. Override constants count as constants: the driver sees them folded.

mod common;

use naga::{AddressSpace, Expression, Function, Handle, Module, Statement};
use std::collections::{HashMap, HashSet};

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum Kind {
    Const,
    Uniform,
    Varying,
}

fn join(a: Kind, b: Kind) -> Kind {
    a.max(b)
}

type Local = Handle<naga::LocalVariable>;
type State = HashMap<Local, Kind>;

fn join_states(a: &State, b: &State) -> State {
    let mut out = a.clone();
    for (k, v) in b {
        let e = out.entry(*k).or_insert(Kind::Const);
        *e = join(*e, *v);
    }
    out
}

/// One function's analysis for one set of argument kinds (for pointer arguments, the pointee's).
struct Frame<'a> {
    func: &'a Function,
    args: Vec<Kind>,
    values: HashMap<Handle<Expression>, Kind>,
    ret: Kind,
    /// Joined kinds stored through each pointer argument.
    effects: Vec<Kind>,
}

struct Analysis<'a> {
    module: &'a Module,
    source: &'a str,
    memo: HashMap<(Handle<Function>, Vec<Kind>), (Kind, Vec<Kind>)>,
    /// (line in the composed source, the line's text, the function).
    findings: Vec<(u32, String, String)>,
}

/// The local variable or pointer argument a pointer expression points into, and whether it is
/// the whole variable.
enum Root {
    Local(Handle<naga::LocalVariable>, bool),
    Arg(u32),
    Global(Handle<naga::GlobalVariable>),
    Other,
}

impl<'a> Analysis<'a> {
    fn root(&self, f: &Function, mut e: Handle<Expression>) -> Root {
        let mut whole = true;
        loop {
            match f.expressions[e] {
                Expression::LocalVariable(l) => return Root::Local(l, whole),
                Expression::FunctionArgument(i) => return Root::Arg(i),
                Expression::GlobalVariable(g) => return Root::Global(g),
                Expression::Access { base, .. } | Expression::AccessIndex { base, .. } => {
                    whole = false;
                    e = base;
                }
                _ => return Root::Other,
            }
        }
    }

    /// The indices along a pointer chain are all constants (lavapipe inlines only loads at
    /// constant offsets).
    fn constant_chain(&self, frame: &mut Frame<'a>, state: &State, mut e: Handle<Expression>) -> bool {
        let func: &'a Function = frame.func;
        loop {
            match func.expressions[e] {
                Expression::Access { base, index } => {
                    if self.eval(frame, state, index) != Kind::Const {
                        return false;
                    }
                    e = base;
                }
                Expression::AccessIndex { base, .. } => e = base,
                _ => return true,
            }
        }
    }

    fn load(&self, frame: &mut Frame<'a>, state: &State, pointer: Handle<Expression>) -> Kind {
        match self.root(frame.func, pointer) {
            Root::Local(l, _) => state.get(&l).copied().unwrap_or(Kind::Const),
            Root::Arg(i) => frame.args[i as usize],
            Root::Global(g) if self.module.global_variables[g].space == AddressSpace::Uniform => {
                if self.constant_chain(frame, state, pointer) {
                    Kind::Uniform
                } else {
                    Kind::Varying
                }
            }
            _ => Kind::Varying,
        }
    }

    fn eval(&self, frame: &mut Frame<'a>, state: &State, e: Handle<Expression>) -> Kind {
        if let Some(k) = frame.values.get(&e) {
            return *k;
        }
        let func: &'a Function = frame.func;
        let k = match func.expressions[e] {
            Expression::Literal(_) | Expression::Constant(_) | Expression::Override(_) | Expression::ZeroValue(_) => Kind::Const,
            Expression::Compose { ref components, .. } => components.iter().fold(Kind::Const, |k, c| join(k, self.eval(frame, state, *c))),
            Expression::Access { base, index } => join(self.eval(frame, state, base), self.eval(frame, state, index)),
            Expression::AccessIndex { base, .. } => self.eval(frame, state, base),
            Expression::Splat { value, .. } => self.eval(frame, state, value),
            Expression::Swizzle { vector, .. } => self.eval(frame, state, vector),
            Expression::FunctionArgument(i) => frame.args[i as usize],
            Expression::Load { pointer } => self.load(frame, state, pointer),
            Expression::Unary { expr, .. } => self.eval(frame, state, expr),
            Expression::Binary { left, right, .. } => join(self.eval(frame, state, left), self.eval(frame, state, right)),
            Expression::Select { condition, accept, reject } => {
                let c = self.eval(frame, state, condition);
                join(c, join(self.eval(frame, state, accept), self.eval(frame, state, reject)))
            }
            Expression::Relational { argument, .. } => self.eval(frame, state, argument),
            Expression::Math { arg, arg1, arg2, arg3, .. } => {
                let mut k = self.eval(frame, state, arg);
                for a in [arg1, arg2, arg3].into_iter().flatten() {
                    k = join(k, self.eval(frame, state, a));
                }
                k
            }
            Expression::As { expr, .. } => self.eval(frame, state, expr),
            // Pointers themselves, images, atomics, call results not yet set, array lengths,
            // subgroup and ray-query results: never inlined.
            _ => Kind::Varying,
        };
        frame.values.insert(e, k);
        k
    }

    fn condition(&mut self, frame: &mut Frame<'a>, state: &State, e: Handle<Expression>, record: bool) {
        if record && self.eval(frame, state, e) == Kind::Uniform {
            let loc = frame.func.expressions.get_span(e).location(self.source);
            let line = self.source.lines().nth(loc.line_number.saturating_sub(1) as usize).unwrap_or("").trim().to_string();
            let name = frame.func.name.clone().unwrap_or_default();
            if !self.findings.iter().any(|f| f.0 == loc.line_number) {
                self.findings.push((loc.line_number, line, name));
            }
        }
    }

    /// Walks `block` from `state` under enclosing conditions of kind `ctl`; returns the state
    /// after it, the locals it writes and the join of the conditions it branches on. A local
    /// written under a branch becomes a phi of it where the branches meet: of the condition's kind
    /// too (lavapipe takes no phi for a uniform unless it is a loop's induction variable; NIR
    /// turns small ones into selects of the condition).
    fn block(&mut self, frame: &mut Frame<'a>, block: &'a naga::Block, mut state: State, record: bool, ctl: Kind) -> (State, HashSet<Local>, Kind) {
        let mut written = HashSet::new();
        let mut conds = Kind::Const;
        for stmt in block.iter() {
            match *stmt {
                Statement::Emit(ref range) => {
                    for e in range.clone() {
                        frame.values.remove(&e);
                        self.eval(frame, &state, e);
                    }
                }
                Statement::Block(ref b) => {
                    let (s, w, c) = self.block(frame, b, state, record, ctl);
                    state = s;
                    written.extend(w);
                    conds = join(conds, c);
                }
                Statement::If { condition, ref accept, ref reject } => {
                    self.condition(frame, &state, condition, record);
                    let c = self.eval(frame, &state, condition);
                    let (a, wa, ca) = self.block(frame, accept, state.clone(), record, join(ctl, c));
                    let (r, wr, cr) = self.block(frame, reject, state.clone(), record, join(ctl, c));
                    state = join_states(&a, &r);
                    for l in wa.union(&wr) {
                        let e = state.entry(*l).or_insert(Kind::Const);
                        *e = join(*e, c);
                    }
                    written.extend(wa.union(&wr).copied());
                    conds = join(conds, join(c, join(ca, cr)));
                }
                Statement::Switch { selector, ref cases } => {
                    self.condition(frame, &state, selector, record);
                    let c = self.eval(frame, &state, selector);
                    let mut out = state.clone();
                    let mut w = HashSet::new();
                    for case in cases {
                        let (s, wc, cc) = self.block(frame, &case.body, state.clone(), record, join(ctl, c));
                        out = join_states(&out, &s);
                        w.extend(wc);
                        conds = join(conds, cc);
                    }
                    for l in &w {
                        let e = out.entry(*l).or_insert(Kind::Const);
                        *e = join(*e, c);
                    }
                    state = out;
                    written.extend(w);
                    conds = join(conds, c);
                }
                Statement::Loop { ref body, ref continuing, break_if } => {
                    // Iterate to the fixpoint (kinds only rise), then once more, recording. What
                    // the loop writes leaves it through its exits: of their conditions' kind.
                    let mut entry = state.clone();
                    let (mut w, mut c);
                    loop {
                        let (s, wb, cb) = self.block(frame, body, entry.clone(), false, ctl);
                        let (s, wc, cc) = self.block(frame, continuing, s, false, join(ctl, cb));
                        w = wb;
                        w.extend(wc);
                        c = join(cb, cc);
                        let next = join_states(&entry, &s);
                        if next == entry {
                            break;
                        }
                        entry = next;
                    }
                    let (s, _, _) = self.block(frame, body, entry.clone(), record, ctl);
                    let (s, _, _) = self.block(frame, continuing, s, record, join(ctl, c));
                    if let Some(b) = break_if {
                        self.condition(frame, &s, b, record);
                        c = join(c, self.eval(frame, &s, b));
                    }
                    state = join_states(&entry, &s);
                    for l in &w {
                        let e = state.entry(*l).or_insert(Kind::Const);
                        *e = join(*e, c);
                    }
                    written.extend(w);
                    conds = join(conds, c);
                }
                Statement::Return { value: Some(v) } => frame.ret = join(frame.ret, join(ctl, self.eval(frame, &state, v))),
                Statement::Store { pointer, value } => {
                    let v = self.eval(frame, &state, value);
                    match self.root(frame.func, pointer) {
                        Root::Local(l, whole) => {
                            let e = state.entry(l).or_insert(Kind::Const);
                            *e = if whole { v } else { join(*e, v) };
                            written.insert(l);
                        }
                        Root::Arg(i) => {
                            let v = join(v, ctl);
                            frame.effects[i as usize] = join(frame.effects[i as usize], v);
                            frame.args[i as usize] = join(frame.args[i as usize], v);
                        }
                        _ => {}
                    }
                }
                Statement::Call { function, ref arguments, result } => {
                    let module: &'a Module = self.module;
                    let callee = &module.functions[function];
                    let mut args = Vec::new();
                    for (a, param) in arguments.iter().zip(&callee.arguments) {
                        let is_ptr = matches!(self.module.types[param.ty].inner, naga::TypeInner::Pointer { .. });
                        args.push(if is_ptr { self.load(frame, &state, *a) } else { self.eval(frame, &state, *a) });
                    }
                    let (ret, effects) = self.function(function, args);
                    for (a, k) in arguments.iter().zip(effects) {
                        match self.root(frame.func, *a) {
                            Root::Local(l, _) if k != Kind::Const => {
                                let e = state.entry(l).or_insert(Kind::Const);
                                *e = join(*e, join(k, ctl));
                                written.insert(l);
                            }
                            Root::Arg(i) => {
                                frame.effects[i as usize] = join(frame.effects[i as usize], join(k, ctl));
                                frame.args[i as usize] = join(frame.args[i as usize], k);
                            }
                            _ => {}
                        }
                    }
                    if let Some(r) = result {
                        frame.values.insert(r, ret);
                    }
                }
                _ => {}
            }
        }
        (state, written, conds)
    }

    fn run(&mut self, func: &'a Function, args: Vec<Kind>) -> (Kind, Vec<Kind>) {
        let n = args.len();
        let mut frame = Frame { func, args, values: HashMap::new(), ret: Kind::Const, effects: vec![Kind::Const; n] };
        let mut state = State::new();
        for (h, l) in func.local_variables.iter() {
            let k = l.init.map_or(Kind::Const, |e| self.eval(&mut frame, &State::new(), e));
            state.insert(h, k);
        }
        self.block(&mut frame, &func.body, state, true, Kind::Const);
        (frame.ret, frame.effects)
    }

    fn function(&mut self, f: Handle<Function>, args: Vec<Kind>) -> (Kind, Vec<Kind>) {
        let key = (f, args.clone());
        if let Some(r) = self.memo.get(&key) {
            return r.clone();
        }
        let module: &'a Module = self.module;
        let r = self.run(&module.functions[f], args);
        self.memo.insert(key, r.clone());
        r
    }
}

/// Branches on uniforms alone in `src`'s entry points: (line, text, function).
fn uniform_branches(src: &str) -> Vec<(u32, String, String)> {
    let module = naga::front::wgsl::parse_str(src).unwrap_or_else(|e| panic!("{}", e.emit_to_string(src)));
    let mut a = Analysis { module: &module, source: src, memo: HashMap::new(), findings: Vec::new() };
    for ep in &module.entry_points {
        let args = vec![Kind::Varying; ep.function.arguments.len()];
        a.run(&ep.function, args);
    }
    a.findings.sort();
    a.findings
}

#[test]
fn no_stage_branches_on_uniforms_alone() {
    let mut failures = Vec::new();
    for (label, src) in common::stage_sources() {
        for (line, text, func) in uniform_branches(&src) {
            failures.push(format!("{label}: line {line} in {func}: {text}"));
        }
    }
    assert!(failures.is_empty(), "branches on uniform values alone (make them override constants or selects):\n{}", failures.join("\n"));
}

/// The check finds what lavapipe inlines: a branch and a loop bound on uniforms alone, also
/// through a function argument and a local variable, and leaves alone what it does not.
#[test]
fn the_check_finds_uniform_branches() {
    let src = r#"
struct U { n: u32, m: u32, r: f32 }
@group(0) @binding(0) var<uniform> u: U;
@group(0) @binding(1) var<storage, read_write> out: array<u32>;
override FLAG: bool = true;

fn count_down(k: u32) -> u32 {
    if k == 0u {                                   // uniform through the argument
        return 1u;
    }
    return k;
}

fn scale(x: ptr<function, u32>, s: u32) {
    *x = *x * s;
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3u) {
    var acc = 0u;
    if u.n == 0u {                                 // uniform
        acc = 1u;
    }
    for (var i = 0u; i < u.m; i++) {               // uniform loop bound, constant start
        acc += i;
    }
    for (var j = gid.x; j < u.m; j += 64u) {       // varying start: not inlined
        acc += j;
    }
    if FLAG && gid.x < u.n {                       // varying
        acc += 2u;
    }
    let t = select(1u, 2u, u.r > 0.0);             // a select: no branch
    var w = u.n;
    scale(&w, 3u);
    if w > 4u {                                    // uniform through a local and a pointer call
        acc += t;
    }
    w = gid.y;
    if w > 4u {                                    // varying after the store
        acc += 1u;
    }
    acc += count_down(u.m);
    acc += count_down(gid.z);
    out[gid.x] = acc;
}
"#;
    let found: Vec<String> = uniform_branches(src).into_iter().map(|(_, text, _)| text).collect();
    let expect = ["if k == 0u {", "if u.n == 0u {", "for (var i = 0u; i < u.m; i++) {", "if w > 4u {"];
    assert_eq!(found.len(), expect.len(), "found: {found:#?}");
    for (f, e) in found.iter().zip(expect) {
        assert!(f.starts_with(e), "found {f:?}, expected {e:?} (all: {found:#?})");
    }
}
