# Ground truth: the synthetic scenario generator and the field-annotation tools.
vl_add_layers(synth annotate tools)
