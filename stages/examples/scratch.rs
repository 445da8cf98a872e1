use stages::*;
fn main() {
    for ms in [454.5, 504.5, 554.5] {
        let v = vehicle::Vehicle::new(ms, 45.45, 170e3).unwrap();
        let space = objectives::DesignSpace::new((17600.0, 35200.0), (1500.0, 4500.0)).unwrap();
        for nodes in [4000, 16000] {
        let grid = freq::SpectralGrid::new(road::RoadInput::new(256e-6, 100.0 / 3.6).unwrap(), Band::THESIS, nodes);
        let dense = objectives::dense_grid(&v, &space, &grid, 21);
        let ex = objectives::extremes(&v, &space, &grid, &dense);
        println!("{ms} {nodes}: {:?} {:?}", ex.argmin[2], ex.min);
        }
    }
}
