//! Bad input never panics, checkpoints: a real checkpoint, mutated in every way a
//! damaged, truncated or hand-edited file can be, is given to `stitch run`,
//! `stitch view` and a resumed sweep. Each mutation either still makes a valid
//! checkpoint, and then the command runs to exit code 0 (the mutations listed in
//! `ACCEPTED_CHECKPOINTS`, exactly), or is refused with exit code 2 and one line on
//! standard error naming the file (the runner and judge: `common/mutate.rs`).

mod common;
use common::mutate::*;
use serde_json::{Value, json};
use std::path::Path;

// ---------------------------------------------------------------------------------
// Checkpoints
// ---------------------------------------------------------------------------------

/// One step of a path into a JSON tree.
#[derive(Clone, Debug)]
enum Key {
    Field(String),
    Index(usize),
}

fn path_name(p: &[Key]) -> String {
    let mut s = String::new();
    for k in p {
        match k {
            Key::Field(f) if s.is_empty() => s.push_str(f),
            Key::Field(f) => s.push_str(&format!(".{f}")),
            Key::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

fn at<'a>(v: &'a mut Value, p: &[Key]) -> &'a mut Value {
    p.iter().fold(v, |v, k| match k {
        Key::Field(f) => &mut v[f.as_str()],
        Key::Index(i) => &mut v[*i],
    })
}

/// Every node of `v` worth mutating: each field of each object, every element of
/// short arrays (vectors), one element (index 5) of long ones.
fn nodes(v: &Value, here: Vec<Key>, out: &mut Vec<Vec<Key>>) {
    let children: Vec<(Key, &Value)> = match v {
        Value::Object(m) => m.iter().map(|(k, c)| (Key::Field(k.clone()), c)).collect(),
        Value::Array(a) if a.len() <= 3 => a
            .iter()
            .enumerate()
            .map(|(i, c)| (Key::Index(i), c))
            .collect(),
        Value::Array(a) => vec![(Key::Index(5), &a[5])],
        _ => vec![],
    };
    for (k, c) in children {
        let mut p = here.clone();
        p.push(k);
        out.push(p.clone());
        nodes(c, p, out);
    }
}

/// A change made to a checkpoint's JSON tree.
type Edit = dyn Fn(&mut Value);

/// A placeholder replaced by raw text after serialisation (JSON values cannot hold
/// `1e999`).
const RAW: &str = "@@raw@@";

/// The mutations of the checkpoint `cp`: (name, file text).
fn checkpoint_mutations(cp: &Value) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    let mut paths = Vec::new();
    nodes(cp, Vec::new(), &mut paths);
    let mut raw = Vec::new();
    for p in &paths {
        let name = path_name(p);
        let mut edits: Vec<(&str, Box<Edit>)> = Vec::new();
        let mut edit = |what: &'static str, f: Box<dyn Fn(&mut Value)>| edits.push((what, f));
        if let Some(Key::Field(f)) = p.last() {
            let mut v = cp.clone();
            at(&mut v, &p[..p.len() - 1])
                .as_object_mut()
                .unwrap()
                .remove(f);
            out.push((format!("drop {name}"), v.to_string()));
        }
        match at(&mut cp.clone(), p).clone() {
            Value::Number(n) => {
                let x = n.as_f64().unwrap();
                edit("null", Box::new(|v| *v = Value::Null));
                edit("nan-string", Box::new(|v| *v = json!("NaN")));
                edit("text", Box::new(|v| *v = json!("fast")));
                if x != 0.0 {
                    edit("zero", Box::new(|v| *v = json!(0.0)));
                }
                if x >= 0.0 {
                    edit(
                        "negative",
                        Box::new(move |v| *v = json!(if x == 0.0 { -1.0 } else { -x })),
                    );
                }
                let mut v = cp.clone();
                *at(&mut v, p) = json!(RAW);
                raw.push((
                    format!("1e999 {name}"),
                    v.to_string().replace(&format!("\"{RAW}\""), "1e999"),
                ));
            }
            Value::Bool(_) => edit("text", Box::new(|v| *v = json!("yes"))),
            Value::String(_) => {
                edit("number", Box::new(|v| *v = json!(7)));
                edit("unknown", Box::new(|v| *v = json!("bogus")));
            }
            Value::Array(a) => {
                edit("object", Box::new(|v| *v = json!({})));
                edit(
                    "shorten-1",
                    Box::new(|v| {
                        v.as_array_mut().unwrap().pop();
                    }),
                );
                if a.len() > 3 {
                    edit(
                        "shorten-3",
                        Box::new(|v| {
                            let a = v.as_array_mut().unwrap();
                            a.truncate(a.len() - 3);
                        }),
                    );
                    edit("empty", Box::new(|v| *v = json!([])));
                }
            }
            Value::Object(_) => edit("array", Box::new(|v| *v = json!([]))),
            Value::Null => {}
        }
        for (what, f) in edits {
            let mut v = cp.clone();
            f(at(&mut v, p));
            out.push((format!("{what} {name}"), v.to_string()));
        }
    }
    out.extend(raw);
    // Threads of n vertices, every array consistent.
    for n in 0..=4usize {
        let mut v = cp.clone();
        let t = v["thread"].as_object_mut().unwrap();
        for (k, a) in t.iter_mut() {
            if let Some(a) = a.as_array_mut() {
                let per_edge = ["vol", "spin", "born"].contains(&k.as_str());
                a.truncate(if per_edge { n.saturating_sub(1) } else { n });
            }
        }
        t.insert("next_id".into(), json!(n));
        out.push((format!("{n}-vertex thread"), v.to_string()));
    }
    // Values no single-field edit above makes.
    let special: [(&str, &Edit); 6] = [
        ("coincident vertices", &|v| {
            v["thread"]["pos"][6] = v["thread"]["pos"][5].clone()
        }),
        ("landed nozzle vertex", &|v| {
            v["thread"]["landed"][1] = json!(true)
        }),
        ("repeated id", &|v| {
            v["thread"]["id"][6] = v["thread"]["id"][5].clone()
        }),
        ("next_id too small", &|v| v["thread"]["next_id"] = json!(3)),
        ("no twisting modulus nor spin regulariser", &|v| {
            v["model"]["twist_factor"] = json!(0.0);
            v["model"]["spin_penalty"] = json!(0.0);
        }),
        ("numerics.h = -0.1", &|v| v["numerics"]["h"] = json!(-0.1)),
    ];
    for (name, f) in special {
        let mut v = cp.clone();
        f(&mut v);
        out.push((name.to_string(), v.to_string()));
    }
    // Truncated, empty and foreign files.
    let text = cp.to_string();
    for k in 0..10 {
        let cut = text.len() * k / 10;
        out.push((format!("truncated at {k}/10"), text[..cut].to_string()));
    }
    out.push((
        "truncated by 1 byte".into(),
        text[..text.len() - 1].to_string(),
    ));
    out.push(("a JSON array".into(), "[1, 2, 3]".into()));
    out.push(("not JSON".into(), "t,x,y,h,v\n0,0,0,1,0\n".into()));
    out
}

/// Mutations after which the checkpoint is still valid and `stitch run` continues it
/// to exit code 0: fields with a default (`thread.landed` and `thread.id`, rebuilt;
/// `nozzle.top_fraction`, `model.capillary_area`; every `numerics` field, `preset`
/// included: a checkpoint records the numerics resolved), the
/// numerics the load takes from the nozzle and the model (`emission_length`,
/// `top_fraction`, `twist`, `capillary`: any value), signed quantities made negative
/// or zero (positions, velocities, spins, the Lagrangian label, lateral gravity, the
/// nozzle's velocity; a free vertex at or below the belt is captured by the next
/// step), counters, `min_volume`, `merge_fraction` (no coarsening) and the time set
/// to zero, no gravity, and the shortest threads that can run (3 and 4 vertices). A
/// restart applies the scenario's `[numerics]`, so the checkpoint's own are only
/// checked.
const ACCEPTED_CHECKPOINTS: &[&str] = &[
    "3-vertex thread",
    "4-vertex thread",
    "drop model.capillary_area",
    "drop nozzle.top_fraction",
    "drop numerics.capillary",
    "drop numerics.capillary_area",
    "drop numerics.capture",
    "drop numerics.contact_height",
    "drop numerics.decay",
    "drop numerics.emission_length",
    "drop numerics.h",
    "drop numerics.jitter",
    "drop numerics.l_near",
    "drop numerics.landing",
    "drop numerics.max_captures",
    "drop numerics.max_halvings",
    "drop numerics.max_speed",
    "drop numerics.merge_fraction",
    "drop numerics.min_volume",
    "drop numerics.preset",
    "drop numerics.seed",
    "drop numerics.top_fraction",
    "drop numerics.twist",
    "drop thread.id",
    "drop thread.landed",
    "empty thread.id",
    "empty thread.landed",
    "negative model.gravity[0]",
    "negative model.gravity[1]",
    "negative nozzle.exit[0]",
    "negative nozzle.exit[1]",
    "negative nozzle.velocity[0]",
    "negative nozzle.velocity[1]",
    "negative nozzle.velocity[2]",
    "negative numerics.emission_length",
    "negative numerics.top_fraction",
    "negative thread.pos[5][2]",
    "zero model.gravity[2]",
    "zero nozzle.emitted",
    "zero numerics.emission_length",
    "zero numerics.merge_fraction",
    "zero numerics.min_volume",
    "zero numerics.top_fraction",
    "zero thread.lag[5]",
    "zero thread.pos[5][0]",
    "zero thread.pos[5][1]",
    "zero thread.pos[5][2]",
    "zero thread.spin[5]",
    "zero thread.vel[5][0]",
    "zero thread.vel[5][1]",
    "zero thread.vel[5][2]",
    "zero time",
    // The two-step scheme's history: none (or h_prev = 0) restarts with an Euler step.
    "drop h_prev",
    "drop numerics.landings_per_substep",
    "drop numerics.max_substeps",
    "drop numerics.scheme",
    "drop thread.prev",
    "empty thread.prev",
    "zero h_prev",
    "zero numerics.landings_per_substep",
    "negative thread.prev[5].pos[2]",
    "zero thread.prev[5].pos[0]",
    "zero thread.prev[5].pos[1]",
    "zero thread.prev[5].pos[2]",
    "zero thread.prev[5].vel[0]",
    "zero thread.prev[5].vel[1]",
    "zero thread.prev[5].vel[2]",
];

/// A real checkpoint: 10 steps of a thread falling onto the belt from H^ = 0.5.
fn make_checkpoint(dir: &Path) -> Value {
    std::fs::write(
        dir.join("first.toml"),
        "[setup]\nheight = 0.5\nduration = 1.0\n\
         [output]\nsnapshot_every = 0.0\ncheckpoint_every = 0.0\n",
    )
    .unwrap();
    let (code, err) = stitch(dir, &["run", "first.toml", "--out", "first", "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    let text = std::fs::read_to_string(dir.join("first/checkpoint.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn every_mutation_of_a_checkpoint_is_refused_with_one_line_or_runs() {
    let s = Scratch::new("checkpoint");
    let cp = make_checkpoint(&s.0);
    let muts = checkpoint_mutations(&cp);
    // `stitch run` continuing the checkpoint for 3 steps.
    let outcomes = parallel(muts.len(), |k| {
        let (name, text) = &muts[k];
        let cp = format!("m{k}.json");
        std::fs::write(s.0.join(&cp), text).unwrap();
        let sc = format!("m{k}.toml");
        std::fs::write(
            s.0.join(&sc),
            format!(
                "[setup]\nheight = 0.5\nduration = 0.3\ncheckpoint = \"{cp}\"\n\
                 [output]\nsnapshot_every = 0.0\ncheckpoint_every = 0.0\n"
            ),
        )
        .unwrap();
        let (code, stderr) = stitch(&s.0, &["run", &sc, "--out", &format!("o{k}"), "--quiet"]);
        Outcome {
            name: name.clone(),
            code,
            stderr,
        }
    });
    let file = |o: &Outcome| {
        let k = muts.iter().position(|m| m.0 == o.name).unwrap();
        format!("m{k}.json")
    };
    judge("stitch run", &outcomes, ACCEPTED_CHECKPOINTS, file);

    // `stitch view` of a directory holding the mutated checkpoint: refused with the
    // same message where the run's load refused it, shown where the run accepted it.
    let views = parallel(muts.len(), |k| {
        let d = s.0.join(format!("v{k}"));
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("checkpoint.json"), &muts[k].1).unwrap();
        let (code, stderr) = stitch(&s.0, &["view", &format!("v{k}")]);
        Outcome {
            name: muts[k].0.clone(),
            code,
            stderr,
        }
    });
    let mut bad = Vec::new();
    for (k, (run, view)) in outcomes.iter().zip(&views).enumerate() {
        let load_error = format!("error: m{k}.json: ");
        let same = run.stderr.strip_prefix(&load_error).map(|reason| {
            view.stderr == format!("error: v{k}/checkpoint.json: {reason}") && view.code == Some(2)
        });
        let ok = match (run.code, same) {
            (_, Some(same)) => same,
            (Some(0), None) => view.code == Some(0),
            // Refused by the restart's own checks, which a view does not make.
            (_, None) => {
                view.code == Some(0)
                    || (view.code == Some(2) && view.stderr.trim().lines().count() == 1)
            }
        };
        if !ok {
            bad.push(format!(
                "{}: run {:?} {:?}, view {:?} {:?}",
                run.name, run.code, run.stderr, view.code, view.stderr
            ));
        }
    }
    assert!(bad.is_empty(), "stitch view:\n{}", bad.join("\n"));
    let shown = views.iter().filter(|v| v.code == Some(0)).count();
    println!(
        "stitch view: {} mutations, {shown} shown (exit 0), {} refused with exit 2",
        views.len(),
        views.len() - shown
    );
}

/// A sweep resumed from a damaged checkpoint stops with one line naming it.
#[test]
fn a_sweep_resumed_from_a_damaged_checkpoint_names_it() {
    let s = Scratch::new("sweep");
    std::fs::write(s.0.join("micro.toml"), MICRO_SWEEP).unwrap();
    let cp_of = |d: &str| {
        s.0.join(d)
            .join("jobs/job-000-h-at-0/settle/checkpoint.json")
    };
    let cases: [(&str, &Edit); 4] = [
        ("shorten-3 thread.vol", &|v| {
            let a = v["thread"]["vol"].as_array_mut().unwrap();
            a.truncate(a.len() - 3)
        }),
        ("1-vertex thread", &|v| {
            for k in ["pos", "vel", "lag", "landed", "id"] {
                v["thread"][k].as_array_mut().unwrap().truncate(1);
            }
            for k in ["vol", "spin", "born"] {
                v["thread"][k].as_array_mut().unwrap().clear();
            }
        }),
        ("numerics.h = -0.1", &|v| v["numerics"]["h"] = json!(-0.1)),
        ("drop thread.landed", &|v| {
            v["thread"].as_object_mut().unwrap().remove("landed");
        }),
    ];
    for (k, (name, f)) in cases.iter().enumerate() {
        let d = format!("s{k}");
        // Stopped in the ramp, which has no checkpoint yet: resuming starts it again
        // from the settled phase's checkpoint.
        let (code, err) = stitch(
            &s.0,
            &[
                "sweep",
                "micro.toml",
                "--out",
                &d,
                "--quiet",
                "--step-budget",
                "30",
            ],
        );
        assert_eq!(code, Some(0), "{err}");
        let cp = cp_of(&d);
        let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&cp).unwrap()).unwrap();
        f(&mut v);
        std::fs::write(&cp, v.to_string()).unwrap();
        let (code, err) = stitch(&s.0, &["sweep", "micro.toml", "--out", &d, "--quiet"]);
        if *name == "drop thread.landed" {
            assert_eq!(code, Some(0), "{name}: {err}");
        } else {
            assert!(
                code == Some(2)
                    && err.trim().lines().count() == 1
                    && err.contains("settle/checkpoint.json: "),
                "{name}: exit {code:?}, {err:?}"
            );
        }
    }
}
