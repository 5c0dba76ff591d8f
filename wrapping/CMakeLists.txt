# Python wrapping inside ITK's build (ITK_WRAP_PYTHON=ON). Wrapped so far: the MeshIO and its factory, whose
# bases ITK wraps. BiomechanicalModel derives from itk::Mesh with double coordinates, which ITK 5.2 does not
# wrap; it follows once the base instantiation is added to the wrapping.
itk_wrap_module(DeformableBiomechanicalModels)
itk_auto_load_submodules()
itk_end_wrap_module()
