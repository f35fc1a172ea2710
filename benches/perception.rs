//! Speed of the perception networks on burn's flex backend with the fused convolution: the
//! visual encoder per view (one view, and the five surround views of a navigation step in one
//! batch), the mask model per 300 × 300 frame (resize, network, softmax, instances), and a
//! training step of each (forward, backward, Adam). Several encoder shapes are timed side by
//! side: the measurement behind the default (README, "Agent: perception").
//! `cargo bench -p agent --bench perception`.

use burn::module::Module;
use burn::optim::GradientsParams;
use burn::tensor::{Device, Distribution, Tensor};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

use agent::FusedAdamConfig;
use agent::perception::{EncoderTrainer, MaskModelConfig, MaskPredictor, VisualEncoderConfig};

/// The encoder shapes compared: (name, config).
fn encoders() -> Vec<(&'static str, VisualEncoderConfig)> {
    vec![
        ("112px_16-32-64-64", VisualEncoderConfig::new()),
        (
            "112px_32-64-128-128",
            VisualEncoderConfig::new().with_channels(vec![32, 64, 128, 128]),
        ),
        (
            "112px_16-32-64-64_deep",
            VisualEncoderConfig::new().with_deep(true),
        ),
        (
            "224px_16-32-64-64-64",
            VisualEncoderConfig::new()
                .with_input_px(224)
                .with_channels(vec![16, 32, 64, 64, 64]),
        ),
    ]
}

fn input(batch: usize, side: usize, device: &Device) -> Tensor<4> {
    Tensor::random(
        [batch, 3, side, side],
        Distribution::Normal(0.0, 1.0),
        device,
    )
}

fn inference(c: &mut Criterion) {
    agent::keep_freed_memory(); // as the `hearth` binary does
    let device = Device::flex();
    device.seed(0);
    let mut g = c.benchmark_group("perception_inference");
    for (name, config) in encoders() {
        let encoder = config.init(&device);
        for views in [1usize, 5] {
            let x = input(views, config.input_px, &device);
            g.throughput(Throughput::Elements(views as u64));
            g.bench_function(format!("encoder_{name}_{views}views"), |b| {
                b.iter(|| encoder.forward(x.clone()).into_data())
            });
        }
    }
    // The default encoder's layers through burn's own conv2d + relu, for the fused kernel's gain.
    let weights: Vec<(Tensor<4>, Tensor<1>)> = [(3, 16), (16, 32), (32, 64), (64, 64)]
        .into_iter()
        .map(|(i, o)| {
            (
                Tensor::random([o, i, 3, 3], Distribution::Normal(0.0, 0.1), &device),
                Tensor::zeros([o], &device),
            )
        })
        .collect();
    for views in [1usize, 5] {
        let x = input(views, 112, &device);
        g.throughput(Throughput::Elements(views as u64));
        g.bench_function(
            format!("encoder_112px_16-32-64-64_burn_conv2d_{views}views"),
            |b| {
                b.iter(|| {
                    let options = burn::tensor::ops::ConvOptions::new([2, 2], [1, 1], [1, 1], 1);
                    weights
                        .iter()
                        .fold(x.clone(), |x, (w, bias)| {
                            burn::tensor::activation::relu(burn::tensor::module::conv2d(
                                x,
                                w.clone(),
                                Some(bias.clone()),
                                options.clone(),
                            ))
                        })
                        .into_data()
                })
            },
        );
    }
    let frame: Vec<u8> = (0..300 * 300 * 3).map(|i| (i * 7 % 251) as u8).collect();
    let view = hearth_api::RgbView {
        width: 300,
        height: 300,
        data: &frame,
    };
    g.throughput(Throughput::Elements(1));
    // Every step resizes the five views to the encoder's input, and a frame the mask model reads
    // to its own.
    for side in [112, 288] {
        g.bench_function(format!("resize_300px_frame_to_{side}px"), |b| {
            b.iter(|| agent::perception::image::resize_rgb(&frame, 300, 300, side))
        });
    }
    // The shipped size, and the high-resolution one `--input-px 288 --crop-px 144` trains.
    for px in [144, 288] {
        let config = MaskModelConfig::new().with_input_px(px);
        let masks = MaskPredictor::new(config.init(&device), (300, 300));
        g.bench_function(format!("masks_{px}px_frame_to_instances"), |b| {
            b.iter(|| masks.instances(&view).unwrap())
        });
        // MCR-Agent's hand-over check: is the OEM's class in view (no instances drawn)?
        let mug = agent::perception::MaskClass::from_name("Mug").unwrap();
        g.bench_function(format!("masks_{px}px_frame_sees_class"), |b| {
            b.iter(|| masks.sees(&masks.grid(&view).unwrap(), mug))
        });
    }
    g.finish();
}

fn training(c: &mut Criterion) {
    agent::keep_freed_memory(); // as training does
    let device = Device::flex().autodiff();
    device.seed(0);
    let mut g = c.benchmark_group("perception_train_step");
    g.sample_size(10);
    for (name, config) in encoders().into_iter().take(2) {
        let batch = 32;
        let mut model = EncoderTrainer::init(&config, &device);
        let mut optim = FusedAdamConfig::new().init();
        let x = input(batch, config.input_px, &device);
        g.throughput(Throughput::Elements(batch as u64));
        g.bench_function(format!("encoder_{name}_batch{batch}"), |b| {
            b.iter(|| {
                let (logits, depth) = model.heads.forward(model.encoder.forward(x.clone()));
                let loss = logits.powi_scalar(2).mean() + depth.mean();
                let grads = GradientsParams::from_grads(loss.backward(), &model);
                model = optim.step(0.001, model.clone(), grads);
            })
        });
    }
    let batch = 16;
    let mut masks = MaskModelConfig::new().init(&device);
    let mut optim = FusedAdamConfig::new().init();
    let x = input(batch, 144, &device);
    g.throughput(Throughput::Elements(batch as u64));
    g.bench_function(format!("masks_144px_batch{batch}"), |b| {
        b.iter(|| {
            let logits = masks.forward(x.clone());
            let loss = burn::tensor::activation::log_softmax(logits, 1)
                .mean()
                .neg();
            let grads = GradientsParams::from_grads(loss.backward(), &masks);
            masks = optim.step(0.001, masks.clone(), grads);
        })
    });
    g.finish();
    let _ = masks.num_params();
}

criterion_group!(benches, inference, training);
criterion_main!(benches);
