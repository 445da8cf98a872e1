use stages::*;
fn main() {
    let b = Band::THESIS;
    for (ms, s0, v, pub_) in [(454.5, 4e-6, 100.0, [0.3217, 0.0021, 0.0011]), (454.5, 256e-6, 100.0, [2.6649, 0.0181, 0.0089]), (454.5,45e-6,60.0,[0.9183,0.0058,0.0031]), (554.5,140e-6,100.0,[1.5922,0.0140,0.0065])] {
        let car = vehicle::QuarterCar::new(vehicle::Vehicle::new(ms, 45.45, 170e3).unwrap(), vehicle::Suspension::new(26400.0, 3000.0).unwrap());
        let road = road::RoadInput::new(s0, v / 3.6).unwrap();
        let m = freq::SpectralGrid::new(road, b, 4000).evaluate(&car);
        println!("{ms} {s0} {v}: acc {:.4} ({}) z {:.5} ({}) y {:.5} ({}) w {:.4} wk {:.4} au {:.3}", m.sprung_accel_rms, pub_[0], m.suspension_deflection_rms, pub_[1], m.tire_deflection_rms, pub_[2], m.sprung_accel_weighted_rms, m.sprung_accel_wk_rms, m.unsprung_accel_rms);
        // time domain
        let course = road::Course { segments: vec![road::Segment::new(s0, v, 200.0).unwrap()] };
        let t0 = std::time::Instant::now();
        let p = road::synthesize(&course, 1e-3, b, 1).unwrap();
        let t1 = t0.elapsed();
        let h = sim::simulate_history(&car.vehicle, &p, &mut sim::Passive(car.suspension)).unwrap();
        let t2 = t0.elapsed();
        let w = iso2631::WkFilter::apply(1e-3, &h.sprung_accel);
        println!("   TD acc {:.4} z {:.5} y {:.5} wk {:.4} au {:.3}  synth {:?} sim {:?}", sim::rms(&h.sprung_accel), sim::rms(&h.suspension_deflection), sim::rms(&h.tire_deflection), sim::rms(&w[20000..]), sim::rms(&h.unsprung_accel), t1, t2-t1);
    }
}
