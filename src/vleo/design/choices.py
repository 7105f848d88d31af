"""The names the profile optimiser accepts, apart from the optimiser (numpy, scipy): `vleo optimise`'s parser
offers them as choices without loading either."""

# paper: the 2D drag function D (Sentman + Appendix B); body: the Sentman drag of the 3D body; piclas: the
# drag of the same 3D body under the DSMC's exact wall kernel (vleo.aero, section model "piclas")
OBJECTIVES = ("paper", "body", "piclas")
GAS_MODELS = ("mixture", "single")  # B summed over species, or one gas of a given molar mass
