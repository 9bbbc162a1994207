vl_add_layers(importers metrics bench report tools)
