<?xml version="1.0" encoding="UTF-8"?>
<!-- AppStream metainfo for Furrow: what software centres show. Checked by
     appstreamcli validate (no network) in packaging/check-package.sh. The id follows the placeholder
     domain of the package's maintainer and homepage (furrow.invalid); change all three together. -->
<component type="desktop-application">
  <id>invalid.furrow.Furrow</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <name>Furrow</name>
  <summary>Calibrate the cameras of field robots and tune crop segmentation</summary>
  <developer_name>Furrow developers</developer_name>
  <description>
    <p>
      Furrow is a workbench for the vision rigs of field robots. A technician calibrates a
      camera or a stereo pair from chessboard captures, sees which captures are bad and how well
      the board covered the image, reads every parameter with its uncertainty, and exports the
      files the robot loads.
    </p>
    <ul>
      <li>Mono (pinhole or fisheye) and stereo calibration with per-view reprojection errors</li>
      <li>Export to OpenCV YAML, ROS camera_info, Kalibr and JSON</li>
      <li>Colour-index segmentation (4B-3R-2G, excess green) with live sliders, scored against masks</li>
      <li>Navigation lines, point clouds (PCD, PLY, KITTI), ground plane and obstacles</li>
      <li>A rig simulator that makes captures with exact ground truth</li>
    </ul>
    <p>
      Every computation of the workbench is also a command, so the same numbers come out of a
      script.
    </p>
  </description>
  <launchable type="desktop-id">furrow.desktop</launchable>
  <url type="homepage">https://furrow.invalid/</url>
  <categories>
    <category>Science</category>
    <category>Engineering</category>
  </categories>
  <keywords>
    <keyword>calibration</keyword>
    <keyword>chessboard</keyword>
    <keyword>stereo</keyword>
    <keyword>lidar</keyword>
    <keyword>segmentation</keyword>
    <keyword>robot</keyword>
  </keywords>
  <provides>
    <binary>furrow</binary>
  </provides>
  <requires>
    <display_length compare="ge">768</display_length>
  </requires>
  <supports>
    <control>pointing</control>
    <control>keyboard</control>
  </supports>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-15">
      <description>
        <p>First packaged release.</p>
      </description>
    </release>
  </releases>
</component>
