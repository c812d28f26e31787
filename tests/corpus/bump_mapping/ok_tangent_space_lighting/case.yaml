description: "l and v carried into tangent space by the transpose of the TBN basis and lit there with the map's normal"
expect: pass
