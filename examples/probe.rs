use wheelrail::model::*;
fn main() {
    let m = Model::paper_default();
    let t0 = std::time::Instant::now();
    let tr = simulate(&m, &SolverOptions::default()).unwrap();
    println!("{:?} {:?}", t0.elapsed(), tr.stats);
    for id in ["F_n","h_o","K_H","a","b","y","psi","xi_spin","F_long","F_lat","M_spin","mu_slip","mu_stick","mu_total","z_w","z_r","z_b"] {
        let o = Output::from_id(id).unwrap();
        let s = tr.get(o);
        let n = s.len();
        let max = s.iter().cloned().fold(f64::MIN, f64::max);
        let min = s.iter().cloned().fold(f64::MAX, f64::min);
        let mean = s.iter().sum::<f64>()/n as f64;
        println!("{id:8} t0={:.4e} t0.1={:.4e} t0.3={:.4e} t1={:.4e} t2={:.4e} tend={:.4e} min={:.4e} max={:.4e} mean={:.4e}", s[0], s[52], s[157], s[525], s[1050], s[n-1], min, max, mean);
    }
    let fnn = tr.get(Output::FN);
    let lost: Vec<f64> = tr.t.iter().zip(fnn).filter(|(_, f)| **f == 0.0).map(|(t,_)| *t).collect();
    println!("lost contact samples: {} first {:?} last {:?}", lost.len(), lost.first(), lost.last());
}
