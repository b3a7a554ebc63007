//! The coefficients of the Rosenbrock method (Rodas5P, Steinebach 2023)
//! in Hairer's transformed form. Rodas4 and Rodas4P2, measured against it
//! (docs/integrator.md), are in the history; no run reaches them.

/// A stiffly accurate Rosenbrock method in Hairer's transformed form:
/// stage i starts from y + Σ_j a[i][j]·k_j at t + c[i]·h and solves
/// (I/(hγ) − J)·k_i = f(stage) + Σ_j (C[i][j]/h)·k_j + h·d[i]·∂f/∂t. The
/// solution is the last stage's point plus its k, and that k is the error
/// estimate (the solution less the embedded one). The dense output is
/// y(θ) = (1 − θ)·y0 + θ·(y1 + (1 − θ)·(r0 + θ·(r1 + θ·r2))), r_m = Σ_j H[m][j]·k_j.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tableau {
    pub name: &'static str,
    pub stages: usize,
    /// Order of the solution (the embedded one is one less).
    pub order: u32,
    pub gamma: f64,
    pub c: [f64; 8],
    pub d: [f64; 8],
    pub a: [[f64; 8]; 8],
    pub cc: [[f64; 8]; 8],
    pub h: [[f64; 8]; 3],
}

impl Tableau {
    /// True when stage i starts from stage i − 1's point plus k_{i−1}
    /// (row i of a is row i − 1 with a 1 after it: Rodas5P's last two
    /// stages), so the step adds one k instead of summing i of them.
    pub fn extends_previous(&self, i: usize) -> bool {
        i > 0 && self.a[i][i - 1] == 1.0 && self.a[i][..i - 1] == self.a[i - 1][..i - 1]
    }
}

const Z8: [f64; 8] = [0.0; 8];

/// Pads a row to eight entries.
const fn row<const K: usize>(v: [f64; K]) -> [f64; 8] {
    let mut r = [0.0; 8];
    let mut i = 0;
    while i < K {
        r[i] = v[i];
        i += 1;
    }
    r
}

/// Rodas5P (Steinebach 2023): eight stages, order 5, built for
/// Prothero–Robinson-type problems, with a fourth-order dense output.
// The coefficients as published, digit for digit.
#[allow(clippy::excessive_precision)]
pub const RODAS5P: Tableau = {
    const A6: [f64; 5] = [
        -7.502_846_399_306_121,
        2.561_846_144_803_919,
        -11.627_539_656_261_098,
        -0.182_687_676_599_422_56,
        0.030_198_172_008_377_946,
    ];
    Tableau {
        name: "Rodas5P",
        stages: 8,
        order: 5,
        gamma: 0.211_937_563_194_290_14,
        c: row([
            0.0,
            0.635_812_689_582_870_4,
            0.409_579_839_339_753_5,
            0.976_930_672_506_071_6,
            0.428_840_360_955_866_4,
            1.0,
            1.0,
            1.0,
        ]),
        d: row([
            0.211_937_563_194_290_14,
            -0.423_875_126_388_580_27,
            -0.338_462_712_623_592_4,
            1.804_645_287_288_273_4,
            2.325_825_639_765_069,
        ]),
        a: [
            Z8,
            row([3.0]),
            row([2.849_394_379_747_939, 0.458_422_422_044_639_23]),
            row([
                -6.954_028_509_809_101,
                2.489_845_061_869_568,
                -10.358_996_098_473_584,
            ]),
            row([
                2.802_998_627_562_896_4,
                0.507_246_473_622_820_6,
                -0.398_831_254_177_052_4,
                -0.047_211_872_304_046_41,
            ]),
            row(A6),
            row([A6[0], A6[1], A6[2], A6[3], A6[4], 1.0]),
            row([A6[0], A6[1], A6[2], A6[3], A6[4], 1.0, 1.0]),
        ],
        cc: [
            Z8,
            row([-14.155_112_264_123_755]),
            row([-17.972_960_358_859_52, -2.859_693_295_451_294]),
            row([
                147.121_502_757_117_16,
                -1.412_214_027_182_13,
                71.689_402_513_023_58,
            ]),
            row([
                165.435_170_248_716_76,
                -0.459_282_345_649_112_6,
                42.909_383_369_586_03,
                -5.961_986_721_573_306,
            ]),
            row([
                24.854_864_614_690_072,
                -3.000_922_700_283_218_6,
                47.493_111_002_076_8,
                5.581_419_782_155_812_5,
                -0.661_069_182_524_947_1,
            ]),
            row([
                30.912_732_140_285_99,
                -3.120_824_334_993_797_4,
                77.799_546_460_708_92,
                34.286_460_282_947_83,
                -19.097_331_116_725_623,
                -28.087_943_162_872_662,
            ]),
            row([
                37.802_771_233_905_63,
                -3.257_196_902_907_227_6,
                112.269_188_494_963_27,
                66.934_723_124_404_7,
                -40.066_189_370_910_02,
                -54.667_802_628_779_68,
                -9.488_616_523_096_27,
            ]),
        ],
        h: [
            row([
                25.948_786_856_663_858,
                -2.557_972_484_584_623_5,
                10.433_815_404_888_879,
                -2.367_925_102_268_520_4,
                0.524_948_541_321_073,
                1.124_108_831_045_040_4,
                0.427_287_619_443_187_4,
                -0.172_022_210_701_554_93,
            ]),
            row([
                -9.915_688_506_951_71,
                -0.968_994_459_411_515_4,
                3.043_803_724_297_845_3,
                -24.495_224_566_215_796,
                20.176_138_334_709_044,
                15.980_663_614_246_51,
                -6.789_040_303_419_874,
                -6.710_236_069_923_372,
            ]),
            row([
                11.419_903_575_922_262,
                2.887_964_514_613_699_4,
                72.921_379_959_960_29,
                80.125_118_346_226_43,
                -52.072_871_366_152_654,
                -59.789_936_252_667_29,
                -0.155_826_842_827_519_13,
                4.883_087_185_713_722,
            ]),
        ],
    }
};
