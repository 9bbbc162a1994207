vl_add_layers(synth annotate tools)
