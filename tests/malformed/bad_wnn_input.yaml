# expect: controllers[0].smc.wnn.inputs[1]: unknown WNN input 'dee' (did you mean 'de'?)
name: bad_wnn_input
controllers:
  - name: hyb
    kind: hybrid_smc
    smc:
      wnn: {inputs: [e, dee], input_scale: [0.01, 0.1]}
