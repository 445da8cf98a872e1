use stages::*;
use stages::select::{Rule, Target::*};
fn main() {
    let ms = 504.5;
    let v = vehicle::Vehicle::new(ms, 45.45, 170e3).unwrap();
    let space = objectives::DesignSpace::new((17600.0, 35200.0), (1500.0, 4500.0)).unwrap();
    let grid = freq::SpectralGrid::new(road::RoadInput::new(256e-6, 100.0 / 3.6).unwrap(), Band::THESIS, 1000);
    let dense = objectives::dense_grid(&v, &space, &grid, 200);
    let ex = objectives::extremes(&v, &space, &grid, &dense);
    let norm: Vec<[f64;4]> = dense.objectives.iter().map(|o| ex.normalise(o)).collect();
    let susp: Vec<f64> = dense.objectives.iter().map(|o| o[1]).collect();
    for (wc, wb) in [([0.1,0.1,1.0,1.0],[1.0,0.0,1.0,1.0]),([0.2,0.2,1.0,1.0],[1.0,0.2,1.0,1.0]),([0.0,0.0,1.0,1.0],[1.0,0.5,0.5,1.0]),([0.0,0.0,1.0,1.0],[1.0,0.0,0.3,1.0])] {
        let rules = vec![
            Rule{class:"C".into(), targets:[Near(1.0/3.0), Near(2.0/3.0), Min, Near(1.0/3.0)], weights:wc, max_suspension_rms_m: None},
            Rule{class:"B".into(), targets:[Near(2.0/3.0), Near(1.0/3.0), Min, Near(2.0/3.0)], weights:wb, max_suspension_rms_m: None},
        ];
        print!("wc={wc:?} wb={wb:?}: ");
        for r in &rules { let i = select::pick(r, &norm, &susp).unwrap(); print!("{} ({:.0},{:.0}) n={:.2?}  ", r.class, dense.ks[i], dense.cs[i], norm[i]); }
        println!();
    }
    // D minimax
    let mut best=(f64::MAX,0);
    for i in 0..norm.len() { if susp_d(&v,&dense,i) < 0.03 { let m = norm[i][0].max(norm[i][2]); if m < best.0 { best=(m,i);} } }
    let i=best.1; println!("D minimax ({:.0},{:.0}) n={:.2?} susp_d={:.4}", dense.ks[i], dense.cs[i], norm[i], susp_d(&v,&dense,i));
}
fn susp_d(v:&vehicle::Vehicle, d:&objectives::DenseGrid, i:usize)->f64{ let g=freq::SpectralGrid::new(road::RoadInput::new(256e-6, 100.0 / 3.6).unwrap(), Band::THESIS, 500); objectives::evaluate(v, vehicle::Suspension::new(d.ks[i],d.cs[i]).unwrap(), &g)[1] }
