<?xml version="1.0"?>
<opencv_storage>
<image_width>1280</image_width>
<image_height>720</image_height>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>Ö</cols>
  <dt>d</dt>
  <data>
    910.2 0. 640.5 0. 909.8 360.2 0. 0. 1.</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>1</rows>
  <cols>4</cols>
  <dt>d</dt>
  <data>
    0.02 -0.01 0.0001 0.0003</data></distortion_coefficients>
</opencv_storage>
