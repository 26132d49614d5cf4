'''The commented template that ``thinwall part new`` writes (it passes ``thinwall part check``).'''

__all__ = ["TEMPLATE"]

TEMPLATE = '''\
# thinwall part file: one workpiece and the measurements made on it.
# Units are in the key names (mm, N, Hz, MPa, t/mm^3). Paths are relative to this file.
# Check it with:  thinwall part check THIS_FILE
name = "my part"
# note = "where the data come from"
# synthetic = false              # true if the measurements were made by a script

[wall]
# Workpiece frame: Xw 0 .. -length_mm, Yw 0 (free top edge) .. -height_mm, Zw through the thickness.
length_mm = 180.0
height_mm = 60.0
thickness_mm = 5.0               # uniform; or instead:
# geometry = "wall.stl"          #   a mesh of the wall (STL/OBJ/PLY), with
# scale = 1000.0                 #   mesh units -> mm (1000 for metres; default 1)
# offset_mm = [0.0, 0.0, 0.0]    #   translation into the workpiece frame
clamped = ["bottom"]             # any of "bottom" (Yw = -height), "left" (Xw = -length), "right" (Xw = 0)
# pockets = [ { x_mm = [-120.0, -60.0], y_mm = [-45.0, -15.0], floor_mm = 2.0 } ]   # from the back face

[material]
name = "Al 6082-T6"              # from the shipped table (thesis Table 3.1): Al 6082-T6, Ti 6Al-4V,
                                 # Stainless steel 304; or give the values (they override the table):
# E_MPa = 70000.0
# poisson = 0.33
# density_t_per_mm3 = 2.70e-9    # 2.70 g/cm^3
damping_ratio = 0.02             # modal damping of the FE FRFs (default 0.02)
# fe_damping = "modal"           # or "rayleigh" (the thesis beam's alpha, beta: 5-20 % on plate modes)

[measurements]
# stiffness = "probe.csv"        # x_mm,y_mm,stiffness_N_per_mm   (or x_mm,y_mm,force_N,displacement_mm)
# frf = "taptests.csv"           # x_mm,y_mm,file  - one measured FRF per tapped point (.uff/.unv or .csv:
#                                #   freq_Hz, re_<u>,im_<u> or mag_<u>,phase_deg, optional coherence;
#                                #   <u> = m_per_N, mm_per_N, m_per_s_per_N, m_per_s2_per_N)
# modes = [ { x_mm = -90.0, y_mm = -6.0, fn_Hz = 900.0, damping_ratio = 0.02, stiffness_N_per_mm = 2000.0 } ]
# sle = "sle.csv"                # x_mm,support_force_N,sle_mm  (optional y_mm; repeats as extra rows)
# position_error = "robot_error.csv"   # x_mm,error_mm along the pass, or "case0" / "case1" / "case2"
# tool_frf = "tool.uff"          # tap test of the tool tip (UFF58 or FRF CSV): lobes use the relative tool-wall FRF
# cuts = "cuts.csv"              # cuts made: rpm,axial_depth_mm,radial_depth_mm,result (stable|chatter)
#                                #   [,chatter_frequency_Hz,x_mm,y_mm,note]  - `thinwall lobes learn`
# frf_supported = [ { force_N = 120.0, file = "sup120.csv", x_mm = -90.0, y_mm = -6.0 } ]   # tap tests with
#                                #   the head in contact: lobes --part fits its k and c to them

[process]
scenario = "scenario_peripheral" # tool and cut: scenario_peripheral | scenario_face | a TOML file
# coefficients = "fit/coefficients.json"   # written by `thinwall fit --out fit`
# group = "6000"                 #   the group to use, if the JSON holds several
# Ktc_N_per_mm2 = 1168.0         # or inline coefficients (Krc_N_per_mm2, Kac_N_per_mm2,
# Krc_N_per_mm2 = 632.0          #   Kte_N_per_mm, Kre_N_per_mm, Kae_N_per_mm)
probe_y_mm = -6.0                # the line the form error is measured on
# tolerance_mm = 0.02            # form tolerance of the finished wall (report: stable speed windows within it)
# spindle_power_kW = 15.0        # spindle power and torque: a depth limit on the lobe chart, and
# spindle_torque_Nm = 30.0       #   the bound of `thinwall lobes --recommend`

[support]
force_limit_N = 350.0            # the support's force limit (ball caster: 350 N)
paths = ["straight"]             # named paths (straight, rectangle, circle) or CSV polylines x_mm,y_mm
# contact_stiffness_N_per_mm = 1.0e4   # the support head as a spring and damper (lobes, report); without
# contact_damping_Ns_per_mm = 0.3      #   them the report assumes the thesis's head (stability.support)
# head = "rubber_roller"         # or a shipped head: rubber_pad, ball_caster_acetal, ball_caster_steel
# robot_stiffness_N_per_mm = 5000.0    # the robot in series with the contact (coupled SLE; default rigid)
# control = "force"              # force (mean contact force held) or position (the head is a spring)
'''
