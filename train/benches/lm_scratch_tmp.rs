fn main() {
    let which = std::env::args().nth(1).unwrap_or_default();
    let n = 10_000_000;
    let mut v: Vec<f64> = (0..n).map(|i| (i as f64) * 1e-6 - 5.0).collect();
    if which == "fast" {
        for x in v.iter_mut() { *x = hialpha_train::nn::fast_tanh::tanh(*x); }
    } else {
        for x in v.iter_mut() { *x = <f64 as hialpha_core::real::Real>::tanh(*x); }
    }
    println!("{}", v.iter().sum::<f64>());
}
