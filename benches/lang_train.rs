//! Training throughput of the language encoder (PCC head): one epoch over 640 synthetic
//! instructions of 12 tokens, batches of 64, forward + backward + Adam, with 128 LSTM units per
//! direction (Hearth's default) and 512 (the paper's), on burn's flex backend (or the one
//! `HEARTH_BURN_BACKEND` names).
//! Criterion reports the time per epoch and, as "thrpt", instructions per second. The agent crate's bench:
//! `cargo bench -p agent --bench lang_train`; another backend with
//! `HEARTH_BURN_BACKEND=ndarray cargo bench -p agent --features ndarray --bench lang_train`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

use agent::{Example, LangModule, TrainConfig, train};

fn synthetic() -> Vec<Example> {
    let words = [
        "walk", "to", "the", "fridge", "pick", "up", "apple", "put", "it", "in", "sink", "turn",
        "left", "right", "heat", "mug",
    ];
    (0..640)
        .map(|i| {
            let text: Vec<&str> = (0..12)
                .map(|k| words[(i * 7 + k * 3) % words.len()])
                .collect();
            Example {
                text: text.join(" "),
                label: hearth_api::SubgoalKind::ALL[i % 8].name().to_string(),
                group: i,
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let examples = synthetic();
    let mut g = c.benchmark_group("lang_train");
    g.sample_size(10);
    // Criterion's "thrpt" line is then instructions per second.
    g.throughput(Throughput::Elements(examples.len() as u64));
    // Hearth's default size, and the paper's (512 units per direction).
    for hidden in [128, 512] {
        let config = TrainConfig {
            epochs: 1,
            min_count: 1,
            hidden,
            ..TrainConfig::new(LangModule::Pcc)
        };
        let dir =
            std::env::temp_dir().join(format!("hearth-lang-bench-{}-{hidden}", std::process::id()));
        g.bench_function(format!("pcc_epoch_640x12_hidden{hidden}"), |b| {
            b.iter(|| {
                let _ = std::fs::remove_dir_all(&dir);
                train(&examples, &[], &config, &dir, &mut |_, _| {}).unwrap()
            })
        });
        let _ = std::fs::remove_dir_all(&dir);
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
