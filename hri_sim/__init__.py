"""The MuJoCo HSR work-delivery cell driven by synthesized GR(1) controllers."""
