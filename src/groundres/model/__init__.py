"""The rotorcraft model: its parts, damper laws and elements, the paper's form, the multiblade equations."""
