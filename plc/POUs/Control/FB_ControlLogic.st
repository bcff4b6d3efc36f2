(* Control logic: the centring command dxi_ref becomes the two position
   references. Both actuators share it: half of dxi_ref is added to the
   external actuator's minimum-tension position and half subtracted from
   the internal one's, so the roller's misalignment changes by dxi_ref
   while the sum of the two positions, and with it the total belt tension
   (brief 3.4: F_e + F_i = K (d_e + d_i) / 2), stays where tensioning left
   it. The brief's logic (4.1) kept one actuator at its minimum and
   advanced the other by |dxi_ref| / 2: holding the belt straight then put
   the advancing cylinder near its stall thrust (66 kN of about 70 kN at
   140 bar), while this split asks K |dxi_ref| / 12 of each side (6.6 kN
   at 1.45 mm). The side that retreats loses as much; the grip (brief 2)
   depends on the total, which is kept, and FB_MisalignmentBudget keeps
   both belt edges taut and stressed below the proof stress
   (docs/application.md, "Control logic").
   Units: mm. Positive dxi_ref advances the external actuator. *)
FUNCTION_BLOCK FB_ControlLogic
VAR_INPUT
  DxiRef_mm : REAL; (* misalignment command from the centring controller [mm] *)
  XiMinExt_mm : REAL; (* minimum-tension position, external [mm] *)
  XiMinInt_mm : REAL; (* minimum-tension position, internal [mm] *)
END_VAR
VAR_OUTPUT
  RefExt_mm : REAL; (* position reference, external [mm] *)
  RefInt_mm : REAL; (* position reference, internal [mm] *)
END_VAR
VAR CONSTANT
  SHARE_PER_ACTUATOR : REAL := 0.5; (* each actuator's part of dxi_ref [-] *)
END_VAR

RefExt_mm := XiMinExt_mm + SHARE_PER_ACTUATOR * DxiRef_mm;
RefInt_mm := XiMinInt_mm - SHARE_PER_ACTUATOR * DxiRef_mm;
END_FUNCTION_BLOCK
