//! The fuzzing campaign's harness (stable toolchain: a seeded mutator instead of cargo-fuzz, which
//! needs nightly): each target's corpus (`corpus/<target>/`) mutated `--inputs N` times, every input run
//! under `catch_unwind`; prints inputs, inputs per second, panics and the peak RSS, and keeps the first
//! input that panicked in `target/fuzz-crashes/`. The address space is capped (`--max-memory-mib`, 2048
//! by default) so an input that makes a parser allocate without bound fails loudly instead of swapping.
//!
//! `cargo run --release -p cobotsense-bridge --example fuzz -- [TARGET|all] [--inputs N] [--seed S]`
//! (BENCHMARKS.md has the campaign's figures; not part of `make test`). `--write-mcap-seed FILE` writes
//! the small recording in `corpus/mcap/minimal.mcap` (a bridge recording is ~70 kB of schemas).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::let_underscore_must_use,
    reason = "tests, benches and the fuzzer: a panic is a failed run with its message; results they drop are not under test"
)]

mod mutate;
mod targets;

use std::path::{Path, PathBuf};
use std::time::Instant;

use mutate::{Rng, mutate};
use targets::{TARGETS, Target};

struct Options {
    targets: Vec<&'static Target>,
    inputs: u64,
    seed: u64,
    max_memory_mib: u64,
}

fn parse_options() -> Result<Options, String> {
    let mut options = Options {
        targets: Vec::new(),
        inputs: 10_000_000,
        seed: 1,
        max_memory_mib: 2048,
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut number = |flag: &str| -> Result<u64, String> {
            args.next()
                .and_then(|value| value.replace('_', "").parse().ok())
                .ok_or_else(|| format!("{flag} needs a whole number"))
        };
        match arg.as_str() {
            "--inputs" => options.inputs = number("--inputs")?,
            "--seed" => options.seed = number("--seed")?,
            "--max-memory-mib" => options.max_memory_mib = number("--max-memory-mib")?,
            "--write-mcap-seed" => {
                let path = args.next().ok_or("--write-mcap-seed needs a file")?;
                write_mcap_seed(Path::new(&path)).map_err(|error| format!("{path}: {error}"))?;
                std::process::exit(0);
            }
            "all" => options.targets.extend(TARGETS.iter()),
            name => match TARGETS.iter().find(|target| target.name == name) {
                Some(target) => options.targets.push(target),
                None => {
                    let names: Vec<&str> = TARGETS.iter().map(|target| target.name).collect();
                    return Err(format!("unknown target {name:?}: one of {names:?} or all"));
                }
            },
        }
    }
    if options.targets.is_empty() {
        options.targets.extend(TARGETS.iter());
    }
    Ok(options)
}

fn corpus(target: &Target) -> Vec<Vec<u8>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/fuzz/corpus")
        .join(target.name);
    let mut entries: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|error| panic!("corpus {}: {error}", dir.display()))
        .map(|entry| entry.expect("a corpus entry").path())
        .collect();
    entries.sort();
    let inputs: Vec<Vec<u8>> = entries
        .iter()
        .map(|path| std::fs::read(path).expect("a corpus file"))
        .collect();
    assert!(!inputs.is_empty(), "corpus {} is empty", dir.display());
    inputs
}

/// Two raw serial lines (one HC, one TOF) on one `/serial/...` channel, as `--record` writes them.
fn write_mcap_seed(path: &Path) -> Result<(), mcap::McapError> {
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut writer = mcap::Writer::new(file)?;
    let schema = writer.add_schema("cobotsense.SerialLine", "jsonschema", br#"{"type":"object"}"#)?;
    let channel = writer.add_channel(
        schema,
        "/serial/simulator",
        "json",
        &std::collections::BTreeMap::new(),
    )?;
    let lines = [
        (1_000_000_000u64, "HC,0,2961,2918,22.0"),
        (
            1_016_666_667,
            "TOF,0,886.31,876.19,876.78,877.88,880.19,888.80,879.65,891.78,876.67,22.0",
        ),
    ];
    for (sequence, (t_ns, line)) in lines.into_iter().enumerate() {
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: sequence as u32,
            log_time: t_ns,
            publish_time: t_ns,
        };
        let data = format!(r#"{{"line":"{line}","t_ns":{t_ns}}}"#);
        writer.write_to_known_channel(&header, data.as_bytes())?;
    }
    writer.finish()?;
    Ok(())
}

/// Peak resident memory of this process so far, MiB.
fn peak_rss_mib() -> f64 {
    // SAFETY: getrusage writes a `rusage` it is given a valid pointer to; zeroed is a valid rusage.
    let usage = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        libc::getrusage(libc::RUSAGE_SELF, &mut usage);
        usage
    };
    usage.ru_maxrss as f64 / 1024.0
}

fn cap_address_space(mib: u64) {
    let limit = libc::rlimit {
        rlim_cur: mib << 20,
        rlim_max: mib << 20,
    };
    // SAFETY: setrlimit reads the `rlimit` it is given a valid pointer to.
    if unsafe { libc::setrlimit(libc::RLIMIT_AS, &limit) } != 0 {
        eprintln!("fuzz: could not cap the address space at {mib} MiB");
    }
}

fn fuzz(target: &Target, options: &Options) -> u64 {
    let corpus = corpus(target);
    let mut rng = Rng::new(
        options.seed
            ^ target
                .name
                .bytes()
                .fold(0u64, |h, b| h.rotate_left(5) ^ u64::from(b)),
    );
    let (mut panics, started) = (0u64, Instant::now());
    for corpus_input in &corpus {
        (target.run)(corpus_input);
    }
    for index in 0..options.inputs {
        let base = &corpus[rng.below(corpus.len())];
        let other = &corpus[rng.below(corpus.len())];
        let input = mutate(&mut rng, base, other, target.max_len);
        if std::panic::catch_unwind(|| (target.run)(&input)).is_err() {
            panics += 1;
            if panics == 1 {
                let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fuzz-crashes");
                let _ = std::fs::create_dir_all(&dir);
                let path = dir.join(format!("{}-{index}.bin", target.name));
                let _ = std::fs::write(&path, &input);
                eprintln!(
                    "fuzz: {}: input {index} panicked, kept as {}",
                    target.name,
                    path.display()
                );
            }
        }
    }
    let seconds = started.elapsed().as_secs_f64();
    println!(
        "{:<11} {:>11} inputs  {:>9.0} /s  {:>6.1} s  {} panics  peak RSS {:.1} MiB  ({} corpus files)",
        target.name,
        options.inputs,
        options.inputs as f64 / seconds,
        seconds,
        panics,
        peak_rss_mib(),
        corpus.len()
    );
    panics
}

fn main() {
    let options = match parse_options() {
        Ok(options) => options,
        Err(problem) => {
            eprintln!("fuzz: {problem}");
            std::process::exit(2);
        }
    };
    cap_address_space(options.max_memory_mib);
    // Panics are counted, not printed 10^7 times.
    std::panic::set_hook(Box::new(|_| {}));
    let panics: u64 = options.targets.iter().map(|target| fuzz(target, &options)).sum();
    std::process::exit(i32::from(panics > 0));
}
