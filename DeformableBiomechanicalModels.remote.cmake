# Drop this file into ITK's Modules/Remote/ and configure ITK with
# -DModule_DeformableBiomechanicalModels=ON to build the module inside ITK's tree.
itk_fetch_module(
  DeformableBiomechanicalModels
  "Volumetric tetrahedral biomechanical models of the heart (tensor-mass linear elasticity,
transversely isotropic) fitted to and tracked through 4D cardiac images (cine MRI, gated SPECT):
mesh rasterization, exact Voronoi label fill, symmetric affine ICP and tensor-mass deformable model.

For more information, see:

  Sermesant M., Forest C., Pennec X., Delingette H., Ayache N.
  Deformable biomechanical models: application to 4D cardiac image analysis.
  Medical Image Analysis 7(4):475-488, 2003.
"
  MODULE_COMPLIANCE_LEVEL 2
  GIT_REPOSITORY https://github.com/InsightSoftwareConsortium/ITKDeformableBiomechanicalModels.git
  GIT_TAG main
  )
