//Maya ASCII 2017 scene
//Name: hand.ma
requires maya "2017";
currentUnit -l centimeter -a degree -t film;
fileInfo "application" "maya";
createNode transform -s -n "persp";
	setAttr ".t" -type "double3" 9 76 40 ;
createNode camera -s -n "perspShape" -p "persp";
	setAttr ".fl" 35;
createNode transform -n "MoCap";
createNode transform -n "Nose" -p "MoCap";
createNode mesh -n "NoseShape" -p "Nose";
	setAttr ".vir" yes;
createNode transform -n "Chin" -p "MoCap";
createNode script -n "uiConfigurationScriptNode";
	setAttr ".b" -type "string" (
		"// a; script; \"with; quotes\" ;\n"
		+ "more; text");
createNode animCurveTL -n "Nose_translateX";
	setAttr ".tan" 18;
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]"  0 1.5 0.4 1.25
		 0.8 1 1.2
		 0.75;
createNode animCurveTL -n "Nose_translateY";
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:1]"  0 10 0.4 11;
	setAttr ".ktv[2:3]" 0.8 12
		 1.2 13;
createNode animCurveTL -n "Nose_translateZ";
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]"  0 -2 0.4 -2 0.8 -2 1.2 -2.5e-1;
createNode animCurveTL -n "Chin_translateX";
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]"  0 0 0.4 0.1 0.8 0.2 1.2 0.3;
createNode animCurveTL -n "Chin_translateY";
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]"  0 5 0.4 5 0.8 5 1.2 5;
createNode animCurveTL -n "Chin_translateZ";
	setAttr -s 4 ".ktv";
	setAttr ".ktv[0:3]"  0 7 0.4 6 0.8 5 1.2 4;
createNode animCurveTL -n "persp_translateX";
	setAttr -s 2 ".ktv";
	setAttr ".ktv[0:1]"  0 0 1.2 10;
select -ne :time1;
	setAttr ".o" 0;
connectAttr "Nose_translateX.o" "Nose.tx";
connectAttr "Nose_translateY.o" "Nose.ty";
connectAttr "Nose_translateZ.o" "Nose.tz";
connectAttr "Chin_translateX.o" "Chin.tx";
connectAttr "Chin_translateY.o" "Chin.ty";
connectAttr "Chin_translateZ.o" "Chin.tz";
connectAttr "persp_translateX.o" "persp.tx";
connectAttr "NoseShape.iog" ":initialShadingGroup.dsm" -na;
// End of hand.ma
