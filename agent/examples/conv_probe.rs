//! Probe: time of a small convolutional encoder on flex (forward per view; train step).
use burn::module::Module;
use burn::nn::PaddingConfig2d;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::tensor::{Device, Distribution, Tensor, activation::relu};
use std::time::Instant;

#[derive(Module, Debug)]
struct Enc {
    convs: Vec<Conv2d>,
}

impl Enc {
    fn new(channels: &[usize], device: &Device) -> Enc {
        let convs = channels
            .windows(2)
            .map(|w| {
                Conv2dConfig::new([w[0], w[1]], [3, 3])
                    .with_stride([2, 2])
                    .with_padding(PaddingConfig2d::Explicit(1, 1, 1, 1))
                    .init(device)
            })
            .collect();
        Enc { convs }
    }
    fn forward(&self, mut x: Tensor<4>) -> Tensor<4> {
        for c in &self.convs {
            x = relu(c.forward(x));
        }
        x
    }
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let res = args.first().copied().unwrap_or(112);
    let chans: Vec<usize> = if args.len() > 1 {
        args[1..].to_vec()
    } else {
        vec![3, 16, 32, 64, 64]
    };
    let device = Device::flex();
    let enc = Enc::new(&chans, &device);
    for batch in [1usize, 5] {
        let x = Tensor::<4>::random([batch, 3, res, res], Distribution::Default, &device);
        let _ = enc.forward(x.clone()).into_data();
        let t = Instant::now();
        let n = 20;
        for _ in 0..n {
            let _ = enc.forward(x.clone()).into_data();
        }
        let ms = t.elapsed().as_secs_f64() * 1000.0 / (n * batch) as f64;
        let out = enc.forward(x).dims();
        println!("res {res} chans {chans:?} batch {batch}: {ms:.2} ms/view, out {out:?}");
    }
    let ad = device.clone().autodiff();
    let enc = Enc::new(&chans, &ad);
    let x = Tensor::<4>::random([32, 3, res, res], Distribution::Default, &ad);
    let step = || {
        let y = enc.forward(x.clone()).mean();
        let _g = y.backward();
    };
    step();
    let t = Instant::now();
    for _ in 0..3 {
        step();
    }
    println!(
        "train step batch 32: {:.3} s",
        t.elapsed().as_secs_f64() / 3.0
    );
}
