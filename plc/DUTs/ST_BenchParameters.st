(* Data of the machine that several POUs share (brief sections 1-3).
   A POU that needs them declares `Bench : ST_BenchParameters;` and reads
   the defaults below, so each figure is typed once. Sources: brief =
   the engineering brief, derived = computed from it, assumed = ours
   (docs/application.md gives the reasons). *)
TYPE
  ST_BenchParameters :
  STRUCT
    TaskPeriod_s : REAL := 0.001; (* [s] period of the task calling PRG_Main (plc/io.toml) *)
    AreaUp_cm2 : REAL := 50.265; (* [cm2] thrust-side piston area S_up, bore 80 mm (brief 3.1) *)
    AreaDw_cm2 : REAL := 40.087; (* [cm2] rod-side annulus S_dw, rod 36 mm (brief 3.1) *)
    BeltStiffness_N_per_mm : REAL := 55000.0; (* [N/mm] E t L / l of the belt law (brief 3.4, derived) *)
    BeltSection_mm2 : REAL := 360.0; (* [mm2] belt cross-section, 450 mm x 0.8 mm (brief 1) *)
    BendingStress_MPa : REAL := 189.0; (* [MPa] bending stress on the 1 m rollers (brief 2) *)
    ProofStress_MPa : REAL := 440.0; (* [MPa] sigma_0.01%: bending + centrifugal + tight side stay below (brief 2) *)
    StressMargin_MPa : REAL := 10.0; (* [MPa] commands keep this far below the proof stress (assumed: 3 kN of friction in the estimates) *)
    BeltDensity_kg_m3 : REAL := 7800.0; (* [kg/m3] steel (brief 2) *)
    RollerDiameter_m : REAL := 1.0; (* [m] both rollers (brief 1) *)
    BeltLength_m : REAL := 5.6; (* [m] belt length: the micrometer ripple repeats once per revolution (brief 3.4, 3.5) *)
    ThrustBudget_N : REAL := 68000.0; (* [N] highest thrust a command may ever ask of one cylinder (assumed: 1.5 kN under the over-force trip); FB_SupplyEstimate lowers it to what the supply can push *)
    SupplyUseFraction : REAL := 0.9; (* [-] share of the stall thrust at the estimated supply that a command may ask (assumed: the rest for the position loop and static friction) *)
    TankPressure_bar : REAL := 1.0; (* [bar] return-line pressure (assumed, as the plant's) *)
    OverForceTrip_N : REAL := 69500.0; (* [N] estimated thrust of one cylinder that trips (assumed: above the budget, under full supply pressure) *)
    MisalignmentPrior_mm : REAL := 1.45; (* [mm] misalignment of zero drift the source fitted (brief 3.5), travels past contact: the first spin-up's start until FB_MisalignmentLearning has learned the bench's own *)
    DriftGain_mm_s_per_mm_rpm : REAL := 0.0146; (* [mm/s per mm per rpm] slope of the drift law (brief 3.5) *)
    EdgeMinStress_MPa : REAL := 15.0; (* [MPa] the retreating belt edge keeps at least this tight-side stress (assumed: 5.4 kN of edge tension, an eighth of the preload's) *)
    MisalignmentLimit_mm : REAL := 4.0; (* [mm] largest |dxi_ref| (brief 2: bearing protection) *)
    BeltCentre_mm : REAL := 13.0; (* [mm] centred belt as the micrometer reads it (brief 3.5) *)
    LateralWindow_mm : REAL := 5.0; (* [mm] safe half-window around BeltCentre_mm (assumed: 20 % of the 25 mm run-off) *)
    StandstillSpeed_rpm : REAL := 2.0; (* [rpm] below this the roller counts as stopped (assumed: 7 x the speed noise) *)
    SlackForce_N : REAL := 1000.0; (* [N] below this estimated thrust the belt counts as slack (assumed: 2 x dynamic friction) *)
    GripFactorDry : REAL := 3.0; (* [-] total thrust needed per N of tyre load, dry contact (brief 2) *)
    GripFactorWet : REAL := 9.0; (* [-] total thrust needed per N of tyre load, wet contact (brief 2) *)
    StrokeMin_mm : REAL := 0.0; (* [mm] retracted end of the piston stroke (assumed, brief 3.1) *)
    StrokeMax_mm : REAL := 100.0; (* [mm] extended end of the piston stroke (assumed, brief 3.1) *)
  END_STRUCT;
END_TYPE
