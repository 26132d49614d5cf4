"""Where on the thesis's wall the measurements were taken."""

__all__ = ["PROBING_LINE_Y_MM"]

#: The probing line of the thesis and paper D.2: stiffness (Table 6.1, D.2 Table 1) and SLE
#: (Table 6.3) were measured at Yw = -6 mm, 6 mm below the free top edge (workpiece frame). [mm]
PROBING_LINE_Y_MM = -6.0
