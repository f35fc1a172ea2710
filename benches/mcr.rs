//! Speed of MCR-Agent's policies on burn's flex backend, at the shipped sizes: one step of the
//! master policy (five views' features in, action out), the same with the visual encoder on the
//! five 300 × 300 views (what a navigation step costs the agent), one interaction-policy step,
//! and a training step of the master policy (batch 16, 10 steps: forward, backward, Adam), in
//! one pass or as two shards on the machine's cores (`train mcr --grad-shards 2`).
//! `cargo bench -p agent --bench mcr`.

use std::path::Path;

use burn::module::Module;
use burn::optim::GradientsParams;
use burn::tensor::{Device, Distribution, Int, Tensor, TensorData};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use hearth_api::RgbView;

use agent::FusedAdamConfig;
use agent::mcr::{
    InteractionPolicyConfig, MasterPolicy, MasterPolicyConfig, PolicyAction, PolicyData,
    PolicyModule, PolicySizes, Sequence, Shard, Sharding, batch_gradients, channels_last,
    master_loss,
};
use agent::perception::{FeatureEncoder, MaskClass};

const VOCAB: usize = 500;
const CHANNELS: usize = 64;
const CELLS: usize = 49;

fn cells(views: usize, device: &Device) -> Tensor<3> {
    Tensor::random([1, views * CELLS, CHANNELS], Distribution::Normal(0.0, 1.0), device)
}

fn index(i: usize, device: &Device) -> Tensor<1, Int> {
    Tensor::from_data(TensorData::new(vec![i as i64], [1]), device)
}

fn inference(c: &mut Criterion) {
    agent::keep_freed_memory(); // as the `hearth` binary does
    let device = Device::flex();
    device.seed(0);
    let sizes = PolicySizes::default();
    let master = MasterPolicyConfig::new(sizes.core(PolicyModule::Nav, VOCAB, CHANNELS, CELLS))
        .init(&device)
        .valid();
    let inter = InteractionPolicyConfig::new(sizes.core(PolicyModule::Pickup, VOCAB, CHANNELS, CELLS))
        .init(&device)
        .valid();
    let tokens: Vec<usize> = (0..24).map(|k| 2 + k * 7 % (VOCAB - 2)).collect();
    let memory = master.core.read(std::slice::from_ref(&tokens), &device);
    let imemory = inter.core.read(&[tokens[..10].to_vec()], &device);
    let object = index(MaskClass::from_name("Mug").unwrap().index(), &device);
    let mut g = c.benchmark_group("mcr_step");
    g.throughput(Throughput::Elements(1));
    g.bench_function("master_policy", |b| {
        let x = cells(5, &device);
        b.iter(|| {
            let out = master.step(&memory, master.core.start(1, &device), x.clone(), index(0, &device), Some(object.clone()));
            out.logits.into_data()
        })
    });
    let encoder = FeatureEncoder::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/models/encoder"))
        .expect("the shipped encoder");
    let pixels: Vec<u8> = (0..300 * 300 * 3).map(|i| (i * 31 % 251) as u8).collect();
    let view = RgbView { width: 300, height: 300, data: &pixels };
    g.bench_function("master_policy_with_encoder_5_views", |b| {
        b.iter(|| {
            let raw = encoder.encode(&[view; 5]).unwrap();
            let x = channels_last(&raw, 5, CHANNELS, CELLS);
            let x = Tensor::<3>::from_data(TensorData::new(x, [1, 5 * CELLS, CHANNELS]), &device);
            let out = master.step(&memory, master.core.start(1, &device), x, index(0, &device), Some(object.clone()));
            out.logits.into_data()
        })
    });
    g.bench_function("interaction_policy", |b| {
        let x = cells(1, &device);
        b.iter(|| {
            let out = inter.step(&imemory, inter.core.start(1, &device), x.clone(), index(0, &device));
            (out.logits.into_data(), out.class_logits.into_data())
        })
    });
    g.finish();
}

/// 16 navigation sequences of 10 steps over random features.
fn batch_data() -> (PolicyData, Vec<Vec<usize>>) {
    let mut data = PolicyData::empty();
    let mut tokens = Vec::new();
    for k in 0..16 {
        let values: Vec<f32> = (0..11 * 5 * CHANNELS * CELLS)
            .map(|i| ((i * 7919 + k * 31) % 1000) as f32 / 1000.0)
            .collect();
        let e = data.insert_features(11, CHANNELS, CELLS, &values).unwrap();
        let mut actions = vec![PolicyAction::MoveAhead; 9];
        actions.push(PolicyAction::Manipulate);
        data.sequences.push(Sequence {
            episode: e,
            frames: (0..10).collect(),
            classes: vec![None; 10],
            text: String::new(),
            object: MaskClass::from_name("Mug").unwrap(),
            subgoal: vec![0.5; 10],
            progress: (1..=10).map(|t| t as f32 / 10.0).collect(),
            actions,
            taken: None,
            objects: Vec::new(),
        });
        tokens.push((0..24).map(|t| 2 + (t * 13 + k) % (VOCAB - 2)).collect());
    }
    (data, tokens)
}

fn training(c: &mut Criterion) {
    agent::keep_freed_memory(); // as training does
    let device = Device::flex().autodiff();
    device.seed(0);
    let config = MasterPolicyConfig::new(PolicySizes::default().core(PolicyModule::Nav, VOCAB, CHANNELS, CELLS));
    let mut model = config.init(&device);
    let mut optim = FusedAdamConfig::new().init();
    let (data, tokens) = batch_data();
    let ids: Vec<usize> = (0..16).collect();
    let mut g = c.benchmark_group("mcr_train");
    g.sample_size(10);
    g.throughput(Throughput::Elements(16));
    g.bench_function("master_policy_batch16_10_steps", |b| {
        b.iter(|| {
            let loss = master_loss(&model, &data, Shard::whole(&ids), &tokens, (0.2, 0.2), true, false, &device).loss;
            let grads = GradientsParams::from_grads(loss.backward(), &model);
            model = optim.step(1e-3, model.clone(), grads);
        })
    });
    // `train mcr --grad-shards 2`: the batch's two halves on the machine's two cores.
    let loss = |m: &MasterPolicy, d: &PolicyData, s: Shard<'_>, t: &[Vec<usize>], score, dev: &Device| {
        master_loss(m, d, s, t, (0.2, 0.2), true, score, dev)
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    g.bench_function("master_policy_batch16_10_steps_2_shards", |b| {
        b.iter(|| {
            let sharding = Sharding { shards: 2, threads, stream: 0 };
            let (_, grads) = batch_gradients(&model, (&data, &ids, &tokens), sharding, &device, &loss);
            model = optim.step(1e-3, model.clone(), grads);
        })
    });
    g.finish();
}

criterion_group!(benches, inference, training);
criterion_main!(benches);
