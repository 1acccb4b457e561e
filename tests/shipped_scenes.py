"""Each shipped scene (inputs/) at a size that runs in seconds: the --set
arguments the end-to-end tests add."""

SMALL = {  # each shipped scene at a size that runs in seconds
    "default.toml": ["--set", "initial.n=32", "--set", "time.end=0.1"],
    "kelvin_helmholtz_2d_seed.toml": ["--set", "initial.n=40", "--set", "time.end=0.05", "--set", "physics.h=0.025"],
    "kelvin_helmholtz_2d.toml": ["--set", "initial.n=32", "--set", "time.end=0.1"],
    "equilibrium_gas_2d.toml": ["--set", "initial.n=24", "--set", "time.end=0.1"],
    "gresho_vortex_2d.toml": ["--set", "initial.n=32", "--set", "time.end=0.1"],
    "leblanc_1d.toml": ["--set", "initial.n_left=150", "--set", "time.end=0.5"],
    "noh_2d.toml": ["--set", "initial.n=16", "--set", "time.end=0.1"],
    "noh_3d.toml": ["--set", "initial.n=6", "--set", "time.end=0.1"],
    "sedov_blast_2d.toml": ["--set", "initial.n=32", "--set", "time.end=0.02"],
    "sedov_blast_3d.toml": ["--set", "initial.n=12", "--set", "time.end=0.02"],
    "seed_shock_tube.toml": [],
    "sod_1d.toml": [],
    "sod_1d_swift.toml": [],
    "sod_2d.toml": ["--set", "initial.n_left=50"],
    "sod_3d.toml": ["--set", "initial.n_left=20"],
    "square_test_2d.toml": ["--set", "initial.n=16", "--set", "time.end=0.1"],
    "toro123_1d.toml": [],
    "uniform_box_3d.toml": ["--set", "initial.n=12", "--set", "time.end=0.005"],
}
